// Piecewise-linear interface geometry in the unit square and cube (Scardovelli & Zaleski 2000, J. Comput.
// Phys. 164:228). The fluid occupies {(x,y) in [0,1]^2 : m1 x + m2 y <= a}; m = (m1, m2) points out of the
// fluid.
#pragma once

namespace dcflow::plic {

// Area of the fluid part of the unit square (any signs of m1, m2).
double Area(double m1, double m2, double a);
// Line constant a with Area(m1, m2, a) = f, f in [0,1].
double Alpha(double m1, double m2, double f);
// Fluid area inside the sub-rectangle [x0,x1] x [0,1] (StripX) or [0,1] x [y0,y1] (StripY).
double StripX(double m1, double m2, double a, double x0, double x1);
double StripY(double m1, double m2, double a, double y0, double y1);

// The same in the unit cube, {x in [0,1]^3 : m . x <= a} (Scardovelli & Zaleski 2000, sec. 3): the volume,
// its inverse, and the volume inside the slab s0 <= x_d <= s1 across direction d.
double Volume(const double m[3], double a);
double Alpha(const double m[3], double f);
double Slab(const double m[3], double a, int d, double s0, double s1);

} // namespace dcflow::plic
