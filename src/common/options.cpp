#include "common/options.hpp"
#include <petscksp.h>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace dcflow {

static bool ParseReal(const char *s, double *v) {
  char *end = nullptr;
  errno = 0;
  double x = std::strtod(s, &end);
  if (end == s || errno == ERANGE) return false;
  while (*end == ' ') ++end;
  if (*end) return false;
  *v = x;
  return std::isfinite(x);
}

PetscErrorCode OptionCheckReal(const char *name) {
  char buf[256];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, name, buf, sizeof buf, &set));
  if (set) {
    double v;
    DcCheckInput(buf[0] && ParseReal(buf, &v), "option %s: '%s' is not a finite number", name, buf);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionCheckInt(const char *name) {
  char buf[256];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, name, buf, sizeof buf, &set));
  if (set) {
    char *end = nullptr;
    errno = 0;
    long long v = std::strtoll(buf, &end, 10);
    DcCheckInput(buf[0] && end != buf && *end == 0 && errno != ERANGE && v >= PETSC_MIN_INT &&
                     v <= PETSC_MAX_INT,
                 "option %s: '%s' is not a whole number in range", name, buf);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionCheckRealArray(const char *name) {
  char buf[1024];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, name, buf, sizeof buf, &set));
  if (set) {
    DcCheckInput(buf[0], "option %s: needs a comma-separated list of numbers", name);
    std::string s(buf);
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
      double v;
      DcCheckInput(ParseReal(item.c_str(), &v), "option %s: '%s' is not a list of finite numbers", name, buf);
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionRequirePositive(const char *name, PetscReal v) {
  PetscFunctionBeginUser;
  DcCheckInput(v > 0 && std::isfinite((double)v), "option %s: %.6g must be > 0", name, (double)v);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionRequireNonNegative(const char *name, PetscReal v) {
  PetscFunctionBeginUser;
  DcCheckInput(v >= 0 && std::isfinite((double)v), "option %s: %.6g must be >= 0", name, (double)v);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolverCheckTypes(const char *prefix) {
  PetscFunctionBeginUser;
  PetscCall(KSPInitializePackage());
  PetscCall(PCInitializePackage());
  const struct {
    const char *suffix;
    PetscFunctionList list;
  } kinds[] = {{"ksp_type", KSPList}, {"pc_type", PCList}};
  for (const auto &k : kinds) {
    char opt[64], val[256];
    PetscBool set;
    void (*fn)(void) = nullptr;
    PetscCall(PetscSNPrintf(opt, sizeof opt, "-%s%s", prefix, k.suffix));
    PetscCall(PetscOptionsGetString(NULL, NULL, opt, val, sizeof val, &set));
    if (!set) continue;
    PetscCall(PetscFunctionListFind(k.list, val, &fn));
    DcCheckInput(fn, "option %s: unknown type '%s' (-help lists the types this PETSc has)", opt, val);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::vector<std::string> SplitList(const std::string &s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
  }
  return out;
}

PetscErrorCode OptionsUnused(std::vector<std::string> *names) {
  // Options PETSc reads only at finalize, and ours that the driver reads late: query them so they count as
  // used.
  static const char *late[] = {
      "-options_left", "-options_view", "-log_view",       "-malloc_dump",
      "-malloc_debug", "-memory_view",  "-log_trace",      "-malloc_view",
      "-objects_dump", "-checkstack",   "-log_summary",    "-info",
      "-history",      "-nox",          "-on_error_abort", "-mpi_linear_solver_server"};
  PetscInt n;
  char **nm, **val;
  PetscFunctionBeginUser;
  for (const char *o : late) {
    PetscBool has;
    PetscCall(PetscOptionsHasName(NULL, NULL, o, &has));
  }
  PetscCall(PetscOptionsLeftGet(NULL, &n, &nm, &val));
  names->clear();
  for (PetscInt i = 0; i < n; ++i) names->push_back(std::string("-") + nm[i]);
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &nm, &val));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode OptionsAll(std::vector<std::pair<std::string, std::string>> *pairs) {
  char *all;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetAll(NULL, &all));
  pairs->clear();
  // Format: " -name value -name2 -name3 value3"
  std::stringstream ss(all);
  std::string tok, name;
  bool have = false;
  auto is_name = [](const std::string &t) {
    if (t.size() < 2 || t[0] != '-') return false;
    double v;
    return !ParseReal(t.c_str(), &v);
  };
  while (ss >> tok) {
    if (is_name(tok)) {
      if (have) pairs->emplace_back(name, "");
      name = tok;
      have = true;
    } else if (have) {
      pairs->emplace_back(name, tok);
      have = false;
    }
  }
  if (have) pairs->emplace_back(name, "");
  PetscCall(PetscFree(all));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PpeKspCreate(MPI_Comm comm, KSP *ksp) {
  PC pc;
  PetscBool hypre;
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(comm, ksp));
  PetscCall(KSPSetOptionsPrefix(*ksp, "ppe_"));
  PetscCall(KSPSetType(*ksp, KSPCG));
  PetscCall(KSPGetPC(*ksp, &pc));
  PetscCall(PetscHasExternalPackage("hypre", &hypre));
  PetscCall(PCSetType(pc, hypre ? PCHYPRE : PCGAMG));
  PetscCall(KSPSetNormType(*ksp, KSP_NORM_UNPRECONDITIONED)); // the true residual, not AMG's (notes)
  PetscCall(KSPSetTolerances(*ksp, 1e-8, 1e-50, PETSC_DEFAULT, 500));
  PetscCall(KSPSetInitialGuessNonzero(*ksp, PETSC_TRUE));
  PetscCall(KSPSetFromOptions(*ksp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
