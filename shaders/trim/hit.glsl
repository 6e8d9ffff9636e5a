// sc_trim_hit of src/trim/segment.h: what a classification knows when it stops (Alg. 3.1 +
// [123]) — the even-odd answer and, for the coverage estimation of §3.5.4, the closest known
// boundary point and the remaining curve piece (start and end point, face coordinates).
#ifndef SC_TRIM_HIT_GLSL
#define SC_TRIM_HIT_GLSL

struct sc_trim_hit {
    bool inside;       // kept
    bool has_boundary; // false: decided without touching a curve
    vec2 closest;
    vec2 seg_start;
    vec2 seg_end;
    int curve_evals;
};

#endif
