#version 450 core
// disk.vert - one instanced quad per grain (pixel coordinates, y down).
layout(location = 0) in vec4 a_d;    // x, y, radius, theta (counter-clockwise on screen)
layout(location = 1) in vec4 a_col;  // rgb, mark (1 = draw the orientation mark)
uniform vec2 u_viewport;
out vec2 v_local;
flat out vec4 v_col;
flat out float v_r;
flat out vec2 v_dir;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
    float ext = a_d.z + 1.0;
    v_local = corner * ext;
    v_col = a_col;
    v_r = a_d.z;
    v_dir = vec2(cos(a_d.w), -sin(a_d.w));   // screen y is down
    gl_Position = vec4((a_d.xy + v_local) / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
