#version 450 core
// seg.vert - one quad per segment, rectangle or marker (pixel coordinates, y down).
// The quad covers the shape plus one pixel for anti-aliasing; the fragment shader evaluates
// a signed distance in the segment's own frame (u along it from its middle, v across it).
// Instance data is pulled from a storage buffer (3 vec4 per instance): one
// non-instanced draw of 6 vertices per shape, which llvmpipe runs far faster than
// instancing (its draw module handles instances one at a time).
layout(std430, binding = 0) readonly buffer Instances { vec4 inst[]; };
//   vec4 a_p: x1, y1, x2, y2
//   vec4 a_col: rgba
//   vec4 a_par: half-width, cap, ring, dash period
uniform vec2 u_viewport;
out vec2 v_local;
out vec4 v_col;
flat out vec4 v_par;
flat out float v_half_len;
void main() {
    int id = gl_VertexID / 6, k = gl_VertexID % 6;
    vec4 a_p = inst[id * 3 + 0];
    vec4 a_col = inst[id * 3 + 1];
    vec4 a_par = inst[id * 3 + 2];
    const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
    vec2 corner = corners[k] * 2.0 - 1.0;
    vec2 d = a_p.zw - a_p.xy;
    float len = length(d);
    vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 nrm = vec2(-dir.y, dir.x);
    float hw = max(a_par.x, 0.5);
    float ext = hw + 1.0;
    vec2 local = vec2(corner.x * (0.5 * len + ext), corner.y * ext);
    vec2 mid = 0.5 * (a_p.xy + a_p.zw);
    vec2 pos = mid + dir * local.x + nrm * local.y;
    v_local = local;
    v_col = a_col;
    v_par = a_par;
    v_half_len = 0.5 * len;
    // pixel (0,0) is the first row in memory: map y = 0 to NDC -1 (no flip needed on read).
    gl_Position = vec4(pos / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
