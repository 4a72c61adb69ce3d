#include "common/checkpoint.hpp"
#include <hdf5.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <sys/stat.h>

namespace dcflow {

void Definition::Add(const std::string &option, double value) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", value);
  Add(option, std::string(b));
}

std::string Definition::Text() const {
  std::string s;
  for (const auto &[k, v] : items) s += k + " " + v + "\n";
  return s;
}

namespace {

// A string attribute of the root group ("" with *found = false when absent).
std::string RootString(hid_t file, const char *name, bool *found) {
  *found = false;
  if (H5Aexists(file, name) <= 0) return "";
  hid_t a = H5Aopen(file, name, H5P_DEFAULT);
  if (a < 0) return "";
  hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(t) == H5T_STRING) {
    if (H5Tis_variable_str(t) > 0) {
      char *s = nullptr;
      hid_t mt = H5Tcopy(H5T_C_S1);
      H5Tset_size(mt, H5T_VARIABLE);
      if (H5Aread(a, mt, &s) >= 0 && s) out = s, *found = true;
      if (s) H5free_memory(s);
      H5Tclose(mt);
    } else {
      std::string buf(H5Tget_size(t) + 1, '\0');
      if (H5Aread(a, t, buf.data()) >= 0) out = buf.c_str(), *found = true;
    }
  }
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

struct Visit {
  std::string bad; // the first problem met
};

// Reads a dataset whole and checks its numbers finite.
herr_t VisitObject(hid_t loc, const char *name, const H5O_info_t *info, void *data) {
  auto *v = static_cast<Visit *>(data);
  if (info->type != H5O_TYPE_DATASET || !v->bad.empty()) return 0;
  hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) {
    v->bad = std::string("dataset /") + name + " does not open";
    return 1;
  }
  hid_t sp = H5Dget_space(d), t = H5Dget_type(d);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  const H5T_class_t cls = H5Tget_class(t);
  if (n > 0 && (cls == H5T_FLOAT || cls == H5T_INTEGER)) {
    std::vector<double> buf((size_t)n);
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      v->bad = std::string("dataset /") + name + " does not read whole (a truncated or damaged file?)";
    else
      for (size_t k = 0; k < buf.size(); ++k)
        if (!std::isfinite(buf[k])) {
          v->bad = std::string("dataset /") + name + " holds a non-finite value (entry " + std::to_string(k) +
                   " of " + std::to_string((long long)n) + ")";
          break;
        }
  }
  H5Tclose(t);
  H5Sclose(sp);
  H5Dclose(d);
  return v->bad.empty() ? 0 : 1;
}

// What is wrong with the file, or "".
std::string Inspect(const std::string &path, const Definition &def) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return std::string("cannot read it (") + std::strerror(errno) + ")";
  if (S_ISDIR(st.st_mode)) return "it is a folder, not a checkpoint file";
  if (st.st_size == 0) return "it is empty";
  if (H5Fis_hdf5(path.c_str()) <= 0) return "it is not an HDF5 file";
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "it does not open: a truncated or damaged HDF5 file";
  std::string why;
  bool found;
  const std::string kind = RootString(f, kCheckpointKind, &found);
  if (kind != "checkpoint")
    why =
        found
            ? "it is a dcflow " + kind + ", not a checkpoint (restart from checkpoint.h5)"
            : "it is not a dcflow checkpoint (a snapshot, or written by another program or an older dcflow)";
  if (why.empty()) {
    Visit v;
    if (H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, VisitObject, &v, H5O_INFO_BASIC) < 0 && v.bad.empty())
      v.bad = "its contents do not read (a truncated or damaged file?)";
    why = v.bad;
  }
  if (why.empty()) {
    const std::string text = RootString(f, kCheckpointDefinition, &found);
    std::map<std::string, std::string> there;
    std::istringstream ss(text);
    std::string line;
    while (std::getline(ss, line)) {
      const size_t sp = line.find(' ');
      there[line.substr(0, sp)] = sp == std::string::npos ? "" : line.substr(sp + 1);
    }
    for (const auto &[k, val] : def.items) {
      auto it = there.find(k);
      if (it == there.end()) {
        why = "it belongs to another run: it has no " + k + " (this run: " + val + ")";
        break;
      }
      if (it->second != val) {
        why = "it belongs to another run: " + k + " is " + it->second + " there, " + val +
              " in this run (a restart may change -t_end, output cadences, the time step and solver options)";
        break;
      }
      there.erase(it);
    }
    if (why.empty() && !there.empty())
      why = "it belongs to another run: it has " + there.begin()->first + " " + there.begin()->second +
            ", which this run does not";
  }
  H5Fclose(f);
  return why;
}

} // namespace

PetscErrorCode CheckpointValidate(MPI_Comm comm, const std::string &path, const Definition &def) {
  PetscMPIInt rank;
  char msg[1024] = "";
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    // HDF5 would print its error stack for every probe that fails: the one line below says it all.
    H5E_auto2_t fn;
    void *data;
    H5Eget_auto2(H5E_DEFAULT, &fn, &data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    const std::string why = Inspect(path, def);
    H5Eset_auto2(H5E_DEFAULT, fn, data);
    if (!why.empty()) std::snprintf(msg, sizeof msg, "option -restart: '%s': %s", path.c_str(), why.c_str());
  }
  PetscCallMPI(MPI_Bcast(msg, sizeof msg, MPI_CHAR, 0, comm));
  DcCheckInput(!msg[0], "%s", msg);
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
