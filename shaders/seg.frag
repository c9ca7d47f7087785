#version 450 core
// seg.frag - signed distance of a capsule, rectangle, diamond or triangle; 1-pixel smooth
// edge; optional outline ring and dashes. Lines thinner than a pixel are drawn one pixel
// wide with proportionally less alpha, which keeps them smooth instead of broken.
in vec2 v_local;
in vec4 v_col;
flat in vec4 v_par;
flat in float v_half_len;
out vec4 frag;
void main() {
    float hw_true = v_par.x;
    float hw = max(hw_true, 0.5);
    int cap = int(v_par.y + 0.5);
    float ring = v_par.z;
    float dash = v_par.w;
    vec2 p = v_local;
    float d;
    if (cap == 1) {            // capsule
        float u = clamp(p.x, -v_half_len, v_half_len);
        d = length(vec2(p.x - u, p.y)) - hw;
    } else if (cap == 0) {     // rectangle (butt ends)
        vec2 q = abs(p) - vec2(v_half_len, hw);
        d = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
    } else if (cap == 2) {     // diamond
        d = (abs(p.x) + abs(p.y) - hw) * 0.7071068;
    } else {                   // equilateral triangle pointing up (screen y is down)
        const float k = 1.7320508;
        vec2 q = vec2(abs(p.x) - hw, -p.y + hw / k);
        if (q.x + k * q.y > 0.0) q = vec2(q.x - k * q.y, -k * q.x - q.y) * 0.5;
        q.x -= clamp(q.x, -2.0 * hw, 0.0);
        d = -length(q) * sign(q.y);
    }
    if (ring > 0.0) d = abs(d + 0.5 * ring) - 0.5 * ring;
    float a = clamp(0.5 - d, 0.0, 1.0);
    if (hw_true < 0.5) a *= hw_true / 0.5;
    if (dash > 0.0) {
        float u = mod(p.x + v_half_len, dash);
        a *= clamp(0.6 * dash - u + 0.5, 0.0, 1.0) * clamp(u + 0.5, 0.0, 1.0);
    }
    if (a <= 0.0) discard;
    frag = vec4(v_col.rgb, v_col.a * a);
}
