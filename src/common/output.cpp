#include "common/output.hpp"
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

std::string Json::Quote(const std::string &s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
    case '"':
      o += "\\\"";
      break;
    case '\\':
      o += "\\\\";
      break;
    case '\n':
      o += "\\n";
      break;
    case '\t':
      o += "\\t";
      break;
    default:
      if ((unsigned char)c < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", c);
        o += b;
      } else
        o += c;
    }
  }
  return o + "\"";
}

Json &Json::Str(const std::string &k, const std::string &v) {
  return Raw(k, Quote(v));
}
Json &Json::Num(const std::string &k, double v) {
  if (!std::isfinite(v)) return Raw(k, "null");
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return Raw(k, b);
}
Json &Json::Int(const std::string &k, long long v) {
  return Raw(k, std::to_string(v));
}
Json &Json::Bool(const std::string &k, bool v) {
  return Raw(k, v ? "true" : "false");
}
Json &Json::Null(const std::string &k) {
  return Raw(k, "null");
}
Json &Json::Raw(const std::string &k, const std::string &json) {
  for (auto &kv : items_)
    if (kv.first == k) {
      kv.second = json;
      return *this;
    }
  items_.emplace_back(k, json);
  return *this;
}
Json &Json::StrList(const std::string &k, const std::vector<std::string> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Quote(v[i]);
  return Raw(k, s + "]");
}
std::string Json::Text() const {
  std::string s = "{";
  for (size_t i = 0; i < items_.size(); ++i)
    s += (i ? ", " : "") + Quote(items_[i].first) + ": " + items_[i].second;
  return s + "}";
}

std::string XdmfSeries(const std::vector<XdmfEntry> &entries) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto &e : entries) {
    std::string g = e.grid_xml;
    char tbuf[64];
    std::snprintf(tbuf, sizeof tbuf, "<Time Value=\"%.10g\"/>\n", e.t);
    size_t pos = g.find('>');
    g.insert(pos + 2, tbuf);
    o << g;
  }
  o << "</Grid>\n</Domain>\n</Xdmf>\n";
  return o.str();
}

std::string XdmfUniformGrid(const std::string &h5, PetscInt nx, PetscInt ny, double dx, double dy,
                            const std::vector<std::string> &datasets) {
  std::ostringstream o;
  o.precision(12);
  o << "<Grid Name=\"" << h5 << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"2DCoRectMesh\" Dimensions=\"" << ny + 1 << " " << nx + 1 << "\"/>\n"
    << "<Geometry GeometryType=\"ORIGIN_DXDY\">\n"
    << "<DataItem Format=\"XML\" NumberType=\"Float\" Dimensions=\"2\">0 0</DataItem>\n"
    << "<DataItem Format=\"XML\" NumberType=\"Float\" Dimensions=\"2\">" << dy << " " << dx << "</DataItem>\n"
    << "</Geometry>\n";
  for (const auto &d : datasets)
    o << "<Attribute Name=\"" << d << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
      << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << ny << " " << nx
      << "\">" << h5 << ":/" << d << "</DataItem>\n</Attribute>\n";
  o << "</Grid>\n";
  return o.str();
}

std::string XdmfParticles(const std::string &h5, PetscInt n, const std::vector<std::string> &datasets) {
  std::ostringstream o;
  o << "<Grid Name=\"" << h5 << "\" GridType=\"Uniform\">\n"
    << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
    << "<Geometry GeometryType=\"X_Y\">\n";
  for (const char *c : {"x", "y"})
    o << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << n << "\">" << h5
      << ":/particles/" << c << "</DataItem>\n";
  o << "</Geometry>\n";
  for (const auto &d : datasets)
    o << "<Attribute Name=\"" << d << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << n << "\">" << h5
      << ":/particles/" << d << "</DataItem>\n</Attribute>\n";
  o << "</Grid>\n";
  return o.str();
}

} // namespace dcflow
