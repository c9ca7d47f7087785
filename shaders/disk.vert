#version 450 core
// disk.vert - one quad per grain (pixel coordinates, y down).
// Instance data is pulled from a storage buffer (2 vec4 per instance): one
// non-instanced draw of 6 vertices per shape, which llvmpipe runs far faster than
// instancing (its draw module handles instances one at a time).
layout(std430, binding = 0) readonly buffer Instances { vec4 inst[]; };
//   vec4 a_d: x, y, radius, theta (counter-clockwise on screen)
//   vec4 a_col: rgb, mark (1 = draw the orientation mark)
uniform vec2 u_viewport;
out vec2 v_local;
flat out vec4 v_col;
flat out float v_r;
flat out vec2 v_dir;
void main() {
    int id = gl_VertexID / 6, k = gl_VertexID % 6;
    vec4 a_d = inst[id * 2 + 0];
    vec4 a_col = inst[id * 2 + 1];
    const vec2 corners[6] = vec2[6](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(0, 1), vec2(1, 0), vec2(1, 1));
    vec2 corner = corners[k] * 2.0 - 1.0;
    float ext = a_d.z + 1.0;
    v_local = corner * ext;
    v_col = a_col;
    v_r = a_d.z;
    v_dir = vec2(cos(a_d.w), -sin(a_d.w));   // screen y is down
    gl_Position = vec4((a_d.xy + v_local) / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
