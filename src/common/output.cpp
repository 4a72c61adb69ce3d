#include "common/output.hpp"
#include "common/scene.hpp"
#include "common/version.hpp"
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <sys/statvfs.h>
#include <unistd.h>

namespace dcflow {

PetscErrorCode MakeDir(MPI_Comm comm, const std::string &dir) {
  PetscMPIInt rank;
  int ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    ok = std::filesystem::is_directory(dir) ? 1 : 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "option -output_dir: cannot create folder '%s'", dir.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FolderLock::Acquire(MPI_Comm comm, const std::string &dir) {
  PetscMPIInt rank;
  char msg[1024] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  path_ = dir + "/.dcflow.lock";
  if (!rank) {
    char host[256] = "";
    gethostname(host, sizeof host - 1);
    for (int attempt = 0; attempt < 2 && !held_ && !msg[0]; ++attempt) {
      const int fd = open(path_.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
      if (fd >= 0) {
        const std::string who = std::string(host) + " " + std::to_string((long)getpid()) + "\n";
        held_ = write(fd, who.data(), who.size()) == (ssize_t)who.size();
        close(fd);
        if (!held_) std::snprintf(msg, sizeof msg, "option -output_dir: cannot write %s", path_.c_str());
        break;
      }
      if (errno != EEXIST) {
        std::snprintf(msg, sizeof msg, "option -output_dir: cannot create %s (%s)", path_.c_str(),
                      std::strerror(errno));
        break;
      }
      std::ifstream f(path_);
      std::string h;
      long pid = 0;
      f >> h >> pid;
      // A lock of this host whose process is gone was left by a run that died (a signal it could not catch,
      // an MPI abort): take it over.
      if (h == host && pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
        std::fprintf(stderr,
                     "dcflow: warning: %s was left by process %ld, which no longer runs: taken over\n",
                     path_.c_str(), pid);
        std::remove(path_.c_str());
        continue;
      }
      std::snprintf(
          msg, sizeof msg,
          "option -output_dir: %s is in use by another run (process %ld on host %s, %s); wait for it "
          "or choose another -output_dir%s",
          dir.c_str(), pid, h.c_str(), path_.c_str(),
          h == host ? "" : " (if that run is gone, remove the lock file)");
    }
  }
  PetscCallMPI(MPI_Bcast(msg, sizeof msg, MPI_CHAR, 0, comm));
  DcCheckInput(!msg[0], "%s", msg);
  PetscFunctionReturn(PETSC_SUCCESS);
}

void FolderLock::Release() {
  if (held_) std::remove(path_.c_str());
  held_ = false;
}

std::vector<std::string> RunFiles(const std::string &dir) {
  static const char *const names[] = {"summary.json",  "diagnostics.csv", "snapshots.csv",
                                      "snapshots.xmf", "checkpoint.h5",   "collapsed.h5"};
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto &e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string(), ext = e.path().extension().string();
    bool mine =
        ext == ".tmp" || ext == ".png" || (n.rfind("snap_", 0) == 0 && (ext == ".h5" || ext == ".xmf"));
    for (const char *k : names) mine = mine || n == k;
    if (mine) out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double FreeDiskBytes(const std::string &path) {
  struct statvfs st;
  if (statvfs(path.c_str(), &st) != 0) return 0;
  return (double)st.f_bavail * (double)st.f_frsize;
}

double NodeMemoryAvailable() {
  double avail = 0;
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb;
  std::string unit;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") {
      avail = kb * 1024;
      break;
    }
  std::ifstream c("/sys/fs/cgroup/memory.max");
  std::string lim;
  if (c >> lim && lim != "max") {
    const double l = std::atof(lim.c_str());
    if (l > 0 && (avail == 0 || l < avail)) avail = l;
  }
  return avail;
}

PetscErrorCode AtomicCommit(MPI_Comm comm, const std::string &tmp, const std::string &final_path) {
  PetscMPIInt rank;
  int ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Barrier(comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) ok = std::rename(tmp.c_str(), final_path.c_str()) == 0;
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", tmp.c_str(), final_path.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode WriteTextAtomic(MPI_Comm comm, const std::string &path, const std::string &text) {
  PetscMPIInt rank;
  int ok = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    std::string tmp = path + ".tmp";
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    f.close();
    ok = f.good() && std::rename(tmp.c_str(), path.c_str()) == 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "cannot write %s", path.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode WriteTextReserved(MPI_Comm comm, const std::string &path, const std::string &text, bool *ok) {
  PetscMPIInt rank;
  int good = 1;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      f << text;
      f.close();
      good = f.good() && std::rename(tmp.c_str(), path.c_str()) == 0;
    }
    if (!good) {
      std::remove(tmp.c_str());
      // In place, within the blocks the file already has: the text, then blanks up to its old size.
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      good = 0;
      if (!ec && text.size() <= size) {
        FILE *f = std::fopen(path.c_str(), "r+");
        if (f) {
          const std::string pad(size - text.size(), ' ');
          good = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                 std::fwrite(pad.data(), 1, pad.size(), f) == pad.size();
          good = (std::fclose(f) == 0) && good;
        }
      }
      if (!good) std::remove(path.c_str());
    }
  }
  PetscCallMPI(MPI_Bcast(&good, 1, MPI_INT, 0, comm));
  *ok = good;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OpenHdf5(MPI_Comm comm, const std::string &path, PetscFileMode mode, PetscViewer *viewer) {
  PetscFunctionBeginUser;
  if (mode == FILE_MODE_READ) {
    PetscMPIInt rank;
    int ok = 1;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (!rank) {
      std::ifstream f(path);
      ok = f.good();
    }
    PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
    DcCheckInput(ok, "cannot read HDF5 file '%s'", path.c_str());
  }
  PetscCall(PetscViewerHDF5Open(comm, path.c_str(), mode, viewer));
  PetscFunctionReturn(PETSC_SUCCESS);
}

struct Json::Data {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
};
Json::Json() : d_(std::make_unique<Data>()) {}
Json::Json(const Json &o) : d_(std::make_unique<Data>(*o.d_)) {}
Json &Json::operator=(const Json &o) {
  *d_ = *o.d_;
  return *this;
}
Json::~Json() = default;

std::string Json::Quote(const std::string &s) {
  return nlohmann::ordered_json(s).dump();
}
Json &Json::Str(const std::string &k, const std::string &v) {
  d_->j[k] = v;
  return *this;
}
Json &Json::Num(const std::string &k, double v) {
  if (std::isfinite(v))
    d_->j[k] = v;
  else
    d_->j[k] = nullptr;
  return *this;
}
Json &Json::Int(const std::string &k, long long v) {
  d_->j[k] = v;
  return *this;
}
Json &Json::Bool(const std::string &k, bool v) {
  d_->j[k] = v;
  return *this;
}
Json &Json::Null(const std::string &k) {
  d_->j[k] = nullptr;
  return *this;
}
Json &Json::Raw(const std::string &k, const std::string &json) {
  auto v = nlohmann::ordered_json::parse(json, nullptr, false);
  if (v.is_discarded()) v = json; // not JSON: kept as a string rather than thrown
  d_->j[k] = std::move(v);
  return *this;
}
Json &Json::Obj(const std::string &k, const Json &o) {
  d_->j[k] = o.d_->j;
  return *this;
}
Json &Json::StrList(const std::string &k, const std::vector<std::string> &v) {
  d_->j[k] = v;
  return *this;
}
std::string Json::Text() const {
  // Invalid UTF-8 (an option value, a path) is replaced, never thrown at the end of a run.
  return d_->j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string XdmfSeries(const std::vector<XdmfEntry> &entries) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto &e : entries) {
    std::string g = e.grid_xml;
    char tbuf[64];
    std::snprintf(tbuf, sizeof tbuf, "<Time Value=\"%.17g\"/>\n", e.t);
    size_t pos = g.find('>');
    g.insert(pos + 2, tbuf);
    o << g;
  }
  o << "</Grid>\n</Domain>\n</Xdmf>\n";
  return o.str();
}

// One <Attribute> over dataset path (dims: the dataset's shape; a vector's last dimension is its 3
// components).
static void XdmfAttribute(std::ostringstream &o, const std::string &h5, const std::string &path,
                          const XdmfField &f, const char *center, const std::string &dims) {
  o << "<Attribute Name=\"" << f.name << "\" AttributeType=\"" << (f.components == 3 ? "Vector" : "Scalar")
    << "\" Center=\"" << center << "\">\n";
  if (!f.legend.empty()) o << "<Information Name=\"legend\" Value=\"" << f.legend << "\"/>\n";
  o << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << dims
    << (f.components == 3 ? " 3" : "") << "\">" << h5 << ":/" << path << "</DataItem>\n</Attribute>\n";
}

PetscErrorCode CreateUniformNodes(MPI_Comm comm, PetscInt nx, PetscInt ny, double dx, double dy, DM *da,
                                  Vec *xy) {
  PetscScalar ***c;
  PetscInt xs, ys, xm, ym;
  PetscFunctionBeginUser;
  PetscCall(DMDACreate2d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_STAR, nx + 1, ny + 1,
                         PETSC_DECIDE, PETSC_DECIDE, 2, 0, NULL, NULL, da));
  PetscCall(DMSetUp(*da));
  PetscCall(DMCreateGlobalVector(*da, xy));
  PetscCall(PetscObjectSetName((PetscObject)*xy, kXdmfNodes));
  PetscCall(DMDAGetCorners(*da, &xs, &ys, NULL, &xm, &ym, NULL));
  PetscCall(DMDAVecGetArrayDOF(*da, *xy, &c));
  for (PetscInt j = ys; j < ys + ym; ++j)
    for (PetscInt i = xs; i < xs + xm; ++i) c[j][i][0] = i * dx, c[j][i][1] = j * dy;
  PetscCall(DMDAVecRestoreArrayDOF(*da, *xy, &c));
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::string XdmfUniformGrid(const std::string &h5, PetscInt nx, PetscInt ny,
                            const std::vector<XdmfField> &cells) {
  std::ostringstream o;
  o << "<Grid Name=\"" << h5 << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"2DSMesh\" Dimensions=\"" << ny + 1 << " " << nx + 1 << "\"/>\n"
    << "<Geometry GeometryType=\"XY\">\n"
    << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << ny + 1 << " "
    << nx + 1 << " 2\">" << h5 << ":/" << kXdmfNodes << "</DataItem>\n"
    << "</Geometry>\n";
  const std::string dims = std::to_string(ny) + " " + std::to_string(nx);
  for (const auto &f : cells) XdmfAttribute(o, h5, f.name, f, "Cell", dims);
  o << "</Grid>\n";
  return o.str();
}

std::string XdmfUniformGrid3(const std::string &h5, const PetscInt n[3], const double h[3],
                             const std::vector<XdmfField> &cells) {
  std::ostringstream o;
  o.precision(17);
  // XDMF lists the slowest index first: z, y, x.
  o << "<Grid Name=\"" << h5 << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << n[2] + 1 << " " << n[1] + 1 << " "
    << n[0] + 1 << "\"/>\n"
    << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
    << "<DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">0 0 0</DataItem>\n"
    << "<DataItem Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">" << h[2] << " "
    << h[1] << " " << h[0] << "</DataItem>\n"
    << "</Geometry>\n";
  const std::string dims = std::to_string(n[2]) + " " + std::to_string(n[1]) + " " + std::to_string(n[0]);
  for (const auto &f : cells) XdmfAttribute(o, h5, f.name, f, "Cell", dims);
  o << "</Grid>\n";
  return o.str();
}

std::string XdmfParticles(const std::string &h5, PetscInt n, const std::vector<XdmfField> &points) {
  std::ostringstream o;
  const std::string dims = std::to_string(n);
  o << "<Grid Name=\"" << h5 << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
    << "<DataItem Format=\"HDF\" NumberType=\"Int\" Precision=\"" << sizeof(PetscInt) << "\" Dimensions=\""
    << n << "\">" << h5 << ":/particles/vertex</DataItem>\n"
    << "</Topology>\n"
    << "<Geometry GeometryType=\"XY\">\n"
    << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << n << " 2\">" << h5
    << ":/particles/xy</DataItem>\n"
    << "</Geometry>\n";
  for (const auto &f : points) XdmfAttribute(o, h5, "particles/" + f.name, f, "Node", dims);
  o << "</Grid>\n";
  return o.str();
}

PetscErrorCode WriteArray(PetscViewer h5, MPI_Comm comm, const char *name, PetscInt bs, PetscInt n,
                          const double *data) {
  Vec w;
  PetscFunctionBeginUser;
  PetscCall(VecCreateMPIWithArray(comm, bs, n, PETSC_DECIDE, data, &w));
  PetscCall(PetscObjectSetName((PetscObject)w, name));
  PetscCall(VecView(w, h5));
  PetscCall(VecDestroy(&w));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode WriteDatasetInfo(PetscViewer h5, const std::string &path, const char *units,
                                const char *legend) {
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5WriteAttribute(h5, path.c_str(), "units", PETSC_STRING, units));
  if (legend) PetscCall(PetscViewerHDF5WriteAttribute(h5, path.c_str(), "legend", PETSC_STRING, legend));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode WriteFileInfo(PetscViewer h5, const char *method, const Scene &scene) {
  const BuildInfo &b = Build();
  const PetscInt dirty = b.git_dirty;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "method", PETSC_STRING, method));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "scene", PETSC_STRING, scene.name.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "dcflow_version", PETSC_STRING, b.version.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "git_commit", PETSC_STRING, b.git_commit.c_str()));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "git_dirty", PETSC_INT, &dirty));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "build_type", PETSC_STRING, b.build_type.c_str()));
  // The driver's "time" and "step" attributes: an attribute cannot carry its own.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "time_units", PETSC_STRING, "s"));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "domain_lx", PETSC_REAL, &scene.lx));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "domain_ly", PETSC_REAL, &scene.ly));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "length_units", PETSC_STRING, "m"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
