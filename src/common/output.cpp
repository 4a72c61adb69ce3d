#include "common/output.hpp"
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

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
