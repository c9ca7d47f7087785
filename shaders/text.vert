#version 450 core
// text.vert - one instanced quad per glyph; a_box is the glyph's bitmap box relative to the
// text anchor, turned by (cos, sin) about the anchor (0 or 90 degrees in practice).
layout(location = 0) in vec4 a_box;  // x0, y0, w, h
layout(location = 1) in vec4 a_anc;  // anchor x, y, cos, sin
layout(location = 2) in vec4 a_uv;   // u0, v0, u1, v1
layout(location = 3) in vec4 a_col;
uniform vec2 u_viewport;
out vec2 v_uv;
flat out vec4 v_col;
void main() {
    vec2 c = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vec2 l = a_box.xy + c * a_box.zw;
    vec2 p = a_anc.xy + vec2(a_anc.z * l.x + a_anc.w * l.y, -a_anc.w * l.x + a_anc.z * l.y);
    v_uv = mix(a_uv.xy, a_uv.zw, c);
    v_col = a_col;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
