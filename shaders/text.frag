#version 450 core
// text.frag - glyph coverage from the FreeType atlas (one 8-bit channel) times the colour.
in vec2 v_uv;
flat in vec4 v_col;
uniform sampler2D u_atlas;
out vec4 frag;
void main() {
    float a = texture(u_atlas, v_uv).r * v_col.a;
    if (a <= 0.0) discard;
    frag = vec4(v_col.rgb, a);
}
