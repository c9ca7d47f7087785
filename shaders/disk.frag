#version 450 core
// disk.frag - an anti-aliased disk (signed distance to the rim, one-pixel smooth edge) with a
// darker rim and an orientation mark: a radial line from the centre to the rim at theta,
// so rotation shows in an animation. Marks fade out on disks under ~3 px radius.
in vec2 v_local;
flat in vec4 v_col;
flat in float v_r;
flat in vec2 v_dir;
out vec4 frag;
void main() {
    float dist = length(v_local);
    float d = dist - v_r;
    float a = clamp(0.5 - d, 0.0, 1.0);
    if (a <= 0.0) discard;
    vec3 base = v_col.rgb;
    vec3 rim = base * 0.55;
    float rw = clamp(0.12 * v_r, 0.35, 1.5);
    float rim_t = clamp(d + rw + 0.5, 0.0, 1.0);
    // Small disks get no rim (it would grey them out): none under 2.5 px, full from 4.5 px.
    vec3 col = mix(base, rim, rim_t * clamp((v_r - 2.5) * 0.5, 0.0, 1.0));
    if (v_col.a > 0.5) {
        float t = clamp(dot(v_local, v_dir), 0.0, v_r);
        float ld = length(v_local - t * v_dir);
        float mw = max(0.5, 0.09 * v_r);
        float m = clamp(mw + 0.5 - ld, 0.0, 1.0) * clamp((v_r - 2.0) * 0.5, 0.0, 1.0);
        col = mix(col, base * 0.3, m);
    }
    frag = vec4(col, a);
}
