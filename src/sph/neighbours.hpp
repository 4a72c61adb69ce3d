// Neighbour lists by cell lists (the core of the SPH search): particles binned into square cells of half the
// search radius, each particle's neighbours searched in its own and the 24 cells up to two away. Lists are
// kept in CSR form and may be built with a skin (radius = support + skin) and reused for several steps
// (-sph_search_every): a pair closer than the support is then still listed as long as no particle moved more
// than skin/2 since the build.
#pragma once
#include <vector>

namespace dcflow::sph {

struct NeighbourList {
  std::vector<int> offset; // size n + 1: neighbours of particle a are index[offset[a] .. offset[a+1])
  std::vector<int> index;  // neighbour indices (a itself excluded)
  int Count(int a) const { return offset[a + 1] - offset[a]; }
};

// Builds the lists of the first n_owned particles against all n = x.size() particles (owned and ghosts), over
// the box [x0, x1] x [y0, y1] that holds them all.
void BuildNeighbours(const std::vector<double> &x, const std::vector<double> &y, int n_owned, double radius,
                     double x0, double y0, double x1, double y1, NeighbourList *list);

} // namespace dcflow::sph
