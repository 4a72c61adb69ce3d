#include "sph/neighbours.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

void BuildNeighbours(const std::vector<double> &x, const std::vector<double> &y, int n_owned, double radius,
                     double x0, double y0, double x1, double y1, NeighbourList *list) {
  const int n = (int)x.size();
  // Cells at least half the radius wide, searched two cells around: 25 quarter-radius cells, 6.25 r^2 of
  // candidates against 9 r^2 with cells of the radius and their 8 neighbours (the search was 10 % of a dam
  // break's time, rebuilt every step at Courant 0.4).
  constexpr int M = 2;
  const int ncx = std::max(1, (int)std::floor(M * (x1 - x0) / radius)),
            ncy = std::max(1, (int)std::floor(M * (y1 - y0) / radius));
  const double cx = (x1 - x0) / ncx, cy = (y1 - y0) / ncy;
  // Each particle's cell, then a counting sort of the particles by cell (row-major: a row of cells is one
  // contiguous range of the order).
  std::vector<int> ci(n), cj(n), head(ncx * ncy + 1, 0), order(n);
  for (int p = 0; p < n; ++p) {
    ci[p] = std::clamp((int)std::floor((x[p] - x0) / cx), 0, ncx - 1);
    cj[p] = std::clamp((int)std::floor((y[p] - y0) / cy), 0, ncy - 1);
    ++head[cj[p] * ncx + ci[p] + 1];
  }
  for (int c = 0; c < ncx * ncy; ++c) head[c + 1] += head[c];
  std::vector<int> fill(head.begin(), head.end() - 1);
  for (int p = 0; p < n; ++p) order[fill[cj[p] * ncx + ci[p]]++] = p;
  const double r2 = radius * radius;
  list->offset.assign(n_owned + 1, 0);
  list->index.clear();
  for (int a = 0; a < n_owned; ++a) {
    const int i0 = std::max(ci[a] - M, 0), i1 = std::min(ci[a] + M, ncx - 1);
    const double xa = x[a], ya = y[a];
    for (int jj = std::max(cj[a] - M, 0); jj <= std::min(cj[a] + M, ncy - 1); ++jj)
      for (int k = head[jj * ncx + i0]; k < head[jj * ncx + i1 + 1]; ++k) { // cells i0..i1 of row jj
        const int b = order[k];
        const double dx = xa - x[b], dy = ya - y[b];
        if (dx * dx + dy * dy < r2 && b != a) list->index.push_back(b);
      }
    list->offset[a + 1] = (int)list->index.size();
  }
}

} // namespace dcflow::sph
