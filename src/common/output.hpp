// Files a run writes: the output folder, atomic replacement (write "x.tmp", then rename to "x"), the
// diagnostics CSV, a small JSON writer for summary.json, HDF5 viewers and the XDMF index of the snapshots.
#pragma once
#include "common/compat.hpp"
#include <petscviewerhdf5.h>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace dcflow {

PetscErrorCode MakeDir(MPI_Comm comm, const std::string &dir);
// Collective: rank 0 renames after every rank has closed its handles.
PetscErrorCode AtomicCommit(MPI_Comm comm, const std::string &tmp, const std::string &final_path);
// Collective: rank 0 writes text to path atomically.
PetscErrorCode WriteTextAtomic(MPI_Comm comm, const std::string &path, const std::string &text);
PetscErrorCode OpenHdf5(MPI_Comm comm, const std::string &path, PetscFileMode mode, PetscViewer *viewer);

// An ordered JSON object builder (nlohmann::ordered_json underneath): keys keep their first insertion order,
// a repeated key replaces its value in place; Text() is indented by 2 with every double at full (round-trip)
// precision.
class Json {
public:
  Json();
  Json(const Json &o);
  Json &operator=(const Json &o);
  ~Json();
  Json &Str(const std::string &key, const std::string &v);
  Json &Num(const std::string &key, double v); // NaN/inf are written as null
  Json &Int(const std::string &key, long long v);
  Json &Bool(const std::string &key, bool v);
  Json &Null(const std::string &key);
  Json &Raw(const std::string &key, const std::string &json); // json: a valid JSON text
  Json &Obj(const std::string &key, const Json &o);
  Json &StrList(const std::string &key, const std::vector<std::string> &v);
  std::string Text() const;
  static std::string Quote(const std::string &s);

private:
  struct Data;
  std::unique_ptr<Data> d_;
};

// The snapshot index: one XDMF temporal collection over the HDF5 files written so far.
struct XdmfEntry {
  double t;
  std::string grid_xml; // a <Grid> element (without time) describing one file's datasets
};
std::string XdmfSeries(const std::vector<XdmfEntry> &entries);

// XDMF <Grid> for cell-centred scalar datasets of shape (ny, nx) on a uniform grid.
std::string XdmfUniformGrid(const std::string &h5file, PetscInt nx, PetscInt ny, double dx, double dy,
                            const std::vector<std::string> &datasets);
// XDMF <Grid> for particles: datasets "particles/x", "particles/y" and scalars of length n.
std::string XdmfParticles(const std::string &h5file, PetscInt n, const std::vector<std::string> &datasets);

} // namespace dcflow
