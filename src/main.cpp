// dcflow: two-fluid density currents with ISPH and VOF-LES on PETSc. See docs/design.md and README.md.
#include "common/driver.hpp"
#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

static const char help[] =
    "dcflow: lock-exchange gravity currents and dam breaks by VOF-LES (-method les) and ISPH (-method sph).\n"
    "  mpiexec -n 2 dcflow -options_file petsc_options/scenes/lock_exchange.opts \\\n"
    "                      -options_file petsc_options/methods/les.opts [-ppe_pc_type hypre ...]\n";

// Errors about input: options are the same on every rank, so every rank meets them alike.
static bool InputError(PetscErrorCode n) {
  return n == DCFLOW_ERR_INPUT || n == PETSC_ERR_USER || n == PETSC_ERR_ARG_UNKNOWN_TYPE ||
         n == PETSC_ERR_ARG_OUTOFRANGE || n == PETSC_ERR_ARG_WRONG || n == PETSC_ERR_FILE_OPEN;
}

// Errors become one line. Bad input is detected on every rank alike, so rank 0 prints it; other errors print
// on the rank that raised them, with where.
static PetscErrorCode OneLineError(MPI_Comm comm, int line, const char *fun, const char *file,
                                   PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx) {
  if (p != PETSC_ERROR_INITIAL) return n;
  PetscMPIInt wrank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &wrank);
  if (InputError(n)) {
    if (!wrank) fprintf(stderr, "dcflow: error: %s\n", mess && *mess ? mess : "bad input");
  } else {
    const char *text = nullptr;
    PetscErrorMessage(n, &text, NULL);
    fprintf(stderr, "dcflow: error: %s (%s; %s() at %s:%d, rank %d)\n", mess && *mess ? mess : "",
            text ? text : "", fun, file, line, (int)wrank);
  }
  fflush(stderr);
  return n;
}

// What is wrong with options file `path` (given to option `opt`) or the files it includes, or "" when
// nothing is: unreadable, a directory, two options on a line (PETSc stops with a trace on those), or an
// include cycle (PETSc recurses until the stack overflows).
static std::string CheckOptionsFile(const char *opt, const std::string &path,
                                    std::vector<std::pair<std::string, std::string>> chain) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return "cannot read '" + path + "' (" + std::strerror(errno) + ")";
  if (S_ISDIR(st.st_mode)) return "'" + path + "' is a folder, not an options file";
  std::error_code ec;
  const std::string id = std::filesystem::weakly_canonical(path, ec).string();
  for (const auto &c : chain)
    if (c.first == id) {
      std::string cycle;
      for (const auto &d : chain) cycle += d.second + " -> ";
      return "include cycle " + cycle + path;
    }
  chain.emplace_back(id, path);
  std::ifstream f(path);
  if (!f) return "cannot read '" + path + "'";
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    std::istringstream ss(line.substr(0, line.find('#')));
    std::vector<std::string> tok;
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.size() > 2) return path + " line " + std::to_string(n) + ": one option per line (-name value)";
    if (!std::strcmp(opt, "-options_file") && !tok.empty() && tok[0] == "-options_file") {
      if (tok.size() < 2) return path + " line " + std::to_string(n) + ": -options_file needs a file name";
      std::string why = CheckOptionsFile(opt, tok[1], chain);
      if (!why.empty()) return why;
    }
  }
  return "";
}

int main(int argc, char **argv) {
  // PETSc stops at a bad -options_file with a trace (or recurses without end into a file that includes
  // itself): check every file first, and say which in one line.
  for (int k = 1; k < argc; ++k)
    if (!std::strcmp(argv[k], "-options_file") || !std::strcmp(argv[k], "-options_file_yaml")) {
      std::string why = k + 1 < argc ? CheckOptionsFile(argv[k], argv[k + 1], {}) : "needs a file name";
      if (!why.empty()) {
        const char *r = std::getenv("OMPI_COMM_WORLD_RANK");
        if (!r || !std::strcmp(r, "0"))
          fprintf(stderr, "dcflow: error: option %s: %s\n", argv[k], why.c_str());
        return 1;
      }
      ++k;
    }
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) {
    fprintf(stderr, "dcflow: error: PETSc initialisation failed (unreadable -options_file? error %d)\n",
            (int)ierr);
    return 1;
  }
  PetscPushErrorHandler(OneLineError, NULL);
  int code = 0;
  ierr = dcflow::DriverRun(&code);
  if (ierr) {
    // Input errors are collective: finalize cleanly. Anything else may have left a rank behind: abort.
    if (InputError(ierr)) {
      PetscFinalize();
      return dcflow::EXIT_INPUT;
    }
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  ierr = PetscFinalize();
  return ierr ? 2 : code;
}
