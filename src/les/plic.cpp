#include "les/plic.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::plic {

// Reflects to m1, m2 >= 0 and normalises m1 + m2 = 1; returns the shift and scale that map a.
static bool Normalise(double &m1, double &m2, double &a) {
  if (m1 < 0) a -= m1, m1 = -m1;
  if (m2 < 0) a -= m2, m2 = -m2;
  const double s = m1 + m2;
  if (s <= 0) return false;
  m1 /= s, m2 /= s, a /= s;
  return true;
}

double Area(double m1, double m2, double a) {
  if (!Normalise(m1, m2, a)) return a >= 0 ? 1.0 : 0.0;
  if (a <= 0) return 0;
  if (a >= 1) return 1;
  const double mn = std::min(m1, m2), mx = std::max(m1, m2);
  if (a < mn) return a * a / (2 * mn * mx);
  if (a <= mx) return (a - 0.5 * mn) / mx;
  const double b = 1 - a;
  return 1 - b * b / (2 * mn * mx);
}

double Alpha(double m1, double m2, double f) {
  f = std::clamp(f, 0.0, 1.0);
  double shift = 0;
  if (m1 < 0) shift += m1, m1 = -m1; // a = a_normalised * s + shift (shift = sum of the negative components)
  if (m2 < 0) shift += m2, m2 = -m2;
  const double s = m1 + m2;
  if (s <= 0) return 0;
  const double n1 = m1 / s, n2 = m2 / s, mn = std::min(n1, n2), mx = std::max(n1, n2);
  const double f1 = 0.5 * mn / mx;
  double a;
  if (f <= f1)
    a = std::sqrt(2 * mn * mx * f);
  else if (f <= 1 - f1)
    a = mx * f + 0.5 * mn;
  else
    a = 1 - std::sqrt(2 * mn * mx * (1 - f));
  return a * s + shift;
}

double StripX(double m1, double m2, double a, double x0, double x1) {
  const double w = x1 - x0;
  return w <= 0 ? 0 : w * Area(m1 * w, m2, a - m1 * x0);
}

double StripY(double m1, double m2, double a, double y0, double y1) {
  const double w = y1 - y0;
  return w <= 0 ? 0 : w * Area(m1, m2 * w, a - m2 * y0);
}

namespace {

// The cube's plane in Scardovelli & Zaleski's normal form: m reflected to m_i >= 0 (a shifted with it),
// scaled to m1 + m2 + m3 = 1, sorted m1 <= m2 <= m3; components below 1e-9 of the sum are zero (the cubic
// branches divide by 6 m1 m2 m3 and lose the digits of m1 when it is tiny; the volume moves by less than
// 1e-9). Returns false for m = 0. scale and shift map the normal form's alpha back: a = alpha * scale +
// shift.
struct Normal3 {
  double m1, m2, m3, scale, shift;
  bool Set(const double m[3]) {
    double n[3];
    shift = 0;
    for (int d = 0; d < 3; ++d) {
      n[d] = std::fabs(m[d]);
      if (m[d] < 0) shift += m[d];
    }
    scale = n[0] + n[1] + n[2];
    if (scale <= 0) return false;
    for (double &x : n) x = x / scale < 1e-9 ? 0.0 : x / scale;
    std::sort(n, n + 3);
    m1 = n[0], m2 = n[1], m3 = n[2];
    return true;
  }
  // The volume below alpha in [0, 1/2] (the other half by symmetry): five branches, cubic, quadratic or
  // linear, by where alpha lies against m1, m2, min(m1 + m2, m3) (Scardovelli & Zaleski 2000, eq. 23 ff.).
  double Low(double al) const {
    const double m12 = m1 + m2, mm = std::min(m12, m3), pr = 6 * m1 * m2 * m3;
    if (al < m1) return al * al * al / pr;
    if (al < m2) return 0.5 * al * (al - m1) / (m2 * m3) + m1 * m1 / (6 * m2 * m3);
    if (al < mm) return (al * al * al - std::pow(al - m1, 3) - std::pow(al - m2, 3)) / pr;
    if (m12 <= m3) return (al - 0.5 * m12) / m3;
    return (al * al * al - std::pow(al - m1, 3) - std::pow(al - m2, 3) - std::pow(al - m3, 3)) / pr;
  }
  double V(double al) const {
    if (al <= 0) return 0;
    if (al >= 1) return 1;
    return al <= 0.5 ? Low(al) : 1 - Low(1 - al);
  }
  // Its inverse for v in [0, 1/2]: closed forms on the first, second and linear branches; safeguarded Newton
  // on the cubic ones, whose brackets are known.
  double LowInverse(double v) const {
    const double m12 = m1 + m2, mm = std::min(m12, m3), pr = 6 * m1 * m2 * m3;
    if (m1 > 0 && v < Low(m1)) return std::cbrt(pr * v);
    if (m2 > 0 && v < Low(m2)) return 0.5 * (m1 + std::sqrt(std::max(8 * m2 * m3 * v - m1 * m1 / 3, 0.0)));
    if (m12 <= m3) {
      if (v >= Low(m12) || m1 == 0) return m3 * v + 0.5 * m12;
    }
    double lo = m12 <= m3 ? m2 : (v < Low(mm) ? m2 : m3), hi = m12 <= m3 ? m12 : (v < Low(mm) ? mm : 0.5);
    double al = 0.5 * (lo + hi);
    for (int it = 0; it < 60; ++it) {
      const double f = Low(al) - v;
      if (std::fabs(f) <= 1e-15) break;
      if (f > 0)
        hi = al;
      else
        lo = al;
      // dV/dalpha is the plane's area inside the cube over |m| (positive inside the bracket).
      const double h = 1e-7 * (hi - lo + 1e-300), df = (Low(al + h) - Low(al - h)) / (2 * h);
      double next = df > 0 ? al - f / df : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (hi - lo < 1e-15) break;
      al = next;
    }
    return al;
  }
};

} // namespace

double Volume(const double m[3], double a) {
  Normal3 n;
  if (!n.Set(m)) return a >= 0 ? 1.0 : 0.0;
  return n.V((a - n.shift) / n.scale);
}

double Alpha(const double m[3], double f) {
  Normal3 n;
  if (!n.Set(m)) return 0;
  f = std::clamp(f, 0.0, 1.0);
  const double al = f <= 0.5 ? n.LowInverse(f) : 1 - n.LowInverse(1 - f);
  return al * n.scale + n.shift;
}

double Slab(const double m[3], double a, int d, double s0, double s1) {
  const double w = s1 - s0;
  if (w <= 0) return 0;
  double ms[3] = {m[0], m[1], m[2]};
  ms[d] *= w;
  return w * Volume(ms, a - m[d] * s0);
}

} // namespace dcflow::plic
