// Files a run writes: the output folder, atomic replacement (write "x.tmp", then rename to "x"), the
// diagnostics CSV, a small JSON writer for summary.json, HDF5 viewers and the XDMF index of the snapshots.
#pragma once
#include "common/compat.hpp"
#include <petscdmda.h>
#include <petscviewerhdf5.h>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace dcflow {

PetscErrorCode MakeDir(MPI_Comm comm, const std::string &dir);

// One run per output folder: rank 0 holds DIR/.dcflow.lock (host and pid of the holder) for the run's life.
// A second run is refused (input error); the lock of a process that no longer runs on this host is taken over
// with a warning. The destructor releases a lock this process holds.
class FolderLock {
public:
  ~FolderLock() { Release(); }
  PetscErrorCode Acquire(MPI_Comm comm, const std::string &dir);
  void Release();

private:
  std::string path_;
  bool held_ = false;
};

// The files of a run in dir (what dcflow and scripts/plot.py write there), by name, sorted.
std::vector<std::string> RunFiles(const std::string &dir);

// Bytes free for writing in the file system of path (0 when unknown), and the memory this node can give the
// run [bytes]: MemAvailable, or the cgroup's limit if lower.
double FreeDiskBytes(const std::string &path);
double NodeMemoryAvailable();
// Collective: rank 0 renames after every rank has closed its handles.
PetscErrorCode AtomicCommit(MPI_Comm comm, const std::string &tmp, const std::string &final_path);
// Collective: rank 0 writes text to path atomically.
PetscErrorCode WriteTextAtomic(MPI_Comm comm, const std::string &path, const std::string &text);
// Collective: as WriteTextAtomic, and where the file system has no room for the temporary copy (disk full),
// overwrites path in place when text fits in its size (summary.json is reserved at the start for that) or
// removes it: never a stale file. *ok = false when the text could not be written.
PetscErrorCode WriteTextReserved(MPI_Comm comm, const std::string &path, const std::string &text, bool *ok);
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

// One XDMF attribute: a dataset of the grid's shape (a vector: shape + (3,)); integer codes carry a legend
// ("0 fluid, 1 wall left, ...") as an <Information Name="legend"> element (and the HDF5 "legend" attribute).
struct XdmfField {
  std::string name;   // the dataset (relative to the grid's group) and the array name ParaView shows
  int components = 1; // 1 (scalar) or 3 (vector)
  std::string legend = {};
};

// The dataset of a uniform grid's node coordinates, shape (ny + 1, nx + 1, 2) [m]. XDMF's 2DCoRectMesh puts a
// 2D grid in ParaView's YZ plane, and its 3DCoRectMesh with one node layer in z loses the cell data under the
// XDMF (version 2) reader: node coordinates (2DSMesh, XY) place the grid in XY under both readers.
inline constexpr const char *kXdmfNodes = "xy";
// The node coordinates of a uniform nx x ny cell grid from the origin: a dof-2 DMDA over its nodes and a Vec
// named kXdmfNodes (VecView writes it as (ny + 1, nx + 1, 2)).
PetscErrorCode CreateUniformNodes(MPI_Comm comm, PetscInt nx, PetscInt ny, double dx, double dy, DM *da,
                                  Vec *xy);
// XDMF <Grid> for cell-centred datasets of shape (ny, nx) on a uniform grid with its nodes at kXdmfNodes.
std::string XdmfUniformGrid(const std::string &h5file, PetscInt nx, PetscInt ny,
                            const std::vector<XdmfField> &cells);
// XDMF <Grid> for cell-centred datasets of shape (nz, ny, nx) on a uniform 3D grid from the origin, cells
// dx x dy x dz: a 3DCoRectMesh (origin and spacing, no coordinate dataset), which both of ParaView's XDMF
// readers open as an image.
std::string XdmfUniformGrid3(const std::string &h5file, const PetscInt n[3], const double h[3],
                             const std::vector<XdmfField> &cells);
// XDMF <Grid> for n particles: positions "particles/xy" (n, 2), vertex numbers "particles/vertex" (PetscInt,
// 0..n-1: the Xdmf3 reader needs an explicit Polyvertex connectivity) and the point datasets
// "particles/<name>".
std::string XdmfParticles(const std::string &h5file, PetscInt n, const std::vector<XdmfField> &points);

// Collective. One dataset `name` in the viewer's current group from each rank's n values (bs per point, n a
// multiple of bs), the ranks' parts in rank order.
PetscErrorCode WriteArray(PetscViewer h5, MPI_Comm comm, const char *name, PetscInt bs, PetscInt n,
                          const double *data);

// HDF5 attributes of one dataset (absolute path): "units" (SI, "1" for a number) and, for integer codes,
// "legend".
PetscErrorCode WriteDatasetInfo(PetscViewer h5, const std::string &path, const char *units,
                                const char *legend = nullptr);
struct Scene;
// The snapshot file's root attributes: method, scene, dcflow_version, git_commit, git_dirty, build_type,
// time_units, domain_lx, domain_ly, length_units.
PetscErrorCode WriteFileInfo(PetscViewer h5, const char *method, const Scene &scene);

} // namespace dcflow
