// sc_trim_hit of src/trim/segment.h: what a classification knows when it stops (Alg. 3.1 +
// [123]) — the even-odd answer and, for the coverage estimation of §3.5.4, the closest known
// boundary point and the remaining curve piece (start and end point). Unlike the C struct, the
// three points are OFFSETS FROM THE CLASSIFIED POINT p, in face units: a float fragment far
// from the origin (u in [100, 100.02], ulp 7.6e-6) would lose the sub-pixel distances that the
// coverage needs to the rounding of absolute points; the classifiers form the offsets from
// normalised coordinates, where they are exact to ~6e-8 of the domain.
#ifndef SC_TRIM_HIT_GLSL
#define SC_TRIM_HIT_GLSL

struct sc_trim_hit {
    bool inside;       // kept
    bool has_boundary; // false: decided without touching a curve
    vec2 closest;   // - p
    vec2 seg_start; // - p
    vec2 seg_end;   // - p
    int curve_evals;
};

#endif
