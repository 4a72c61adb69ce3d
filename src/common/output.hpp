// Files a run writes: the output folder, atomic replacement (write "x.tmp", then rename to "x"), the
// diagnostics CSV, a small JSON writer for summary.json, HDF5 viewers and the XDMF index of the snapshots.
#pragma once
#include "common/compat.hpp"
#include <petscviewerhdf5.h>
#include <cstdio>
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

// Minimal ordered JSON object builder.
class Json {
public:
  Json &Str(const std::string &key, const std::string &v);
  Json &Num(const std::string &key, double v); // NaN/inf are written as null
  Json &Int(const std::string &key, long long v);
  Json &Bool(const std::string &key, bool v);
  Json &Null(const std::string &key);
  Json &Raw(const std::string &key, const std::string &json);
  Json &Obj(const std::string &key, const Json &o) { return Raw(key, o.Text()); }
  Json &StrList(const std::string &key, const std::vector<std::string> &v);
  std::string Text() const;
  static std::string Quote(const std::string &s);

private:
  std::vector<std::pair<std::string, std::string>> items_;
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
