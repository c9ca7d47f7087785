#version 450 core
// text.vert - one quad per glyph; a_box is the glyph's bitmap box relative to the
// text anchor, turned by (cos, sin) about the anchor (0 or 90 degrees in practice).
// Instance data is pulled from a storage buffer (4 vec4 per instance): one
// non-instanced draw of 6 vertices per shape, which llvmpipe runs far faster than
// instancing (its draw module handles instances one at a time).
layout(std430, binding = 0) readonly buffer Instances { vec4 inst[]; };
//   vec4 a_box: x0, y0, w, h
//   vec4 a_anc: anchor x, y, cos, sin
//   vec4 a_uv: u0, v0, u1, v1
//   vec4 a_col:
uniform vec2 u_viewport;
out vec2 v_uv;
flat out vec4 v_col;
void main() {
    int id = gl_VertexID / 6, k = gl_VertexID % 6;
    vec4 a_box = inst[id * 4 + 0];
    vec4 a_anc = inst[id * 4 + 1];
    vec4 a_uv = inst[id * 4 + 2];
    vec4 a_col = inst[id * 4 + 3];
    const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
    vec2 c = corners[k];
    vec2 l = a_box.xy + c * a_box.zw;
    vec2 p = a_anc.xy + vec2(a_anc.z * l.x + a_anc.w * l.y, -a_anc.w * l.x + a_anc.z * l.y);
    v_uv = mix(a_uv.xy, a_uv.zw, c);
    v_col = a_col;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
