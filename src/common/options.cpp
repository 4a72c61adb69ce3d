#include "common/options.hpp"
#include "common/finite.hpp"
#include <petsc/private/kspimpl.h> // the table of norms a KSP type supports: PETSc 3.18 has no public query
#include <petscksp.h>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace dcflow {

// Replaces PetscVFPrintf while PETSc's printing is to be discarded.
static PetscErrorCode DiscardPrintf(FILE *, const char[], va_list) {
  return 0;
}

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

PetscErrorCode OptionsRealArray(PetscOptionItems *items, const char *name, const char *text,
                                PetscReal *values, PetscInt ndefault, PetscInt *n, PetscBool *set) {
  const PetscBool had = items->printhelp;
  const bool print = had && items->count == 1 && !items->alreadyprinted;
  PetscFunctionBeginUser;
  items->printhelp = PETSC_FALSE; // PETSc's own line is the one replaced
  PetscErrorCode ierr = PetscOptionsRealArray_Private(items, name, text, "", values, n, set);
  items->printhelp = had;
  PetscCall(ierr);
  if (!*set) *n = ndefault;
  if (!print) PetscFunctionReturn(PETSC_SUCCESS);
  const char *prefix = items->prefix ? items->prefix : "";
  if (*n == 0)
    PetscCall((*PetscHelpPrintf)(items->comm, "  -%s%s <none>: %s\n", prefix, name + 1, text));
  else {
    // PETSc's own number format (%g printed through PETSc keeps a decimal point: "2.").
    PetscCall((*PetscHelpPrintf)(items->comm, "  -%s%s <%g", prefix, name + 1, (double)values[0]));
    for (PetscInt i = 1; i < *n; ++i) PetscCall((*PetscHelpPrintf)(items->comm, ",%g", (double)values[i]));
    PetscCall((*PetscHelpPrintf)(items->comm, ">: %s\n", text));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

PetscErrorCode (*g_help_printf)(MPI_Comm, const char[], ...) = nullptr; // PETSc's, while the filter is on

PetscErrorCode FilteredHelp(MPI_Comm comm, const char format[], ...) {
  std::vector<char> buf(512);
  size_t full = 0;
  va_list args;
  PetscFunctionBeginUser;
  va_start(args, format);
  PetscErrorCode ierr = PetscVSNPrintf(buf.data(), buf.size(), format, &full, args);
  va_end(args);
  PetscCall(ierr);
  if (full >= buf.size()) {
    buf.resize(full + 1);
    va_start(args, format);
    ierr = PetscVSNPrintf(buf.data(), buf.size(), format, &full, args);
    va_end(args);
    PetscCall(ierr);
  }
  std::string line(buf.data());
  const std::string empty_man = " ()\n";
  if (line.size() >= empty_man.size() &&
      line.compare(line.size() - empty_man.size(), empty_man.size(), empty_man) == 0)
    line.replace(line.size() - empty_man.size(), empty_man.size(), "\n");
  PetscCall((*g_help_printf)(comm, "%s", line.c_str()));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

PetscErrorCode HelpFilter(bool on) {
  PetscFunctionBeginUser;
  if (on && !g_help_printf) g_help_printf = PetscHelpPrintf, PetscHelpPrintf = FilteredHelp;
  if (!on && g_help_printf) PetscHelpPrintf = g_help_printf, g_help_printf = nullptr;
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

namespace {

// Collects what -help would print while the handler is pushed (PetscHelpPrintf), and nothing else.
std::string *g_help_text = nullptr;

PetscErrorCode CollectHelp(MPI_Comm, const char format[], ...) {
  char line[4096];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (g_help_text) *g_help_text += line;
  return 0;
}

PetscErrorCode SolverOptionNamesOnce(const char *prefix, const std::string &scratch,
                                     std::vector<std::string> *names) {
  PetscOptions db;
  KSP ksp;
  PC pc;
  char kt[256] = KSPCG, pt[256] = PCHYPRE;
  PetscBool set, hypre;
  std::string text;
  PetscFunctionBeginUser;
  PetscCall(PetscHasExternalPackage("hypre", &hypre));
  if (!hypre) PetscCall(PetscStrncpy(pt, PCGAMG, sizeof pt));
  PetscCall(PetscOptionsGetString(NULL, prefix, "-ksp_type", kt, sizeof kt, &set));
  PetscCall(PetscOptionsGetString(NULL, prefix, "-pc_type", pt, sizeof pt, &set));
  PetscCall(PetscOptionsCreate(&db));
  PetscCall(PetscOptionsSetValue(db, "-help", NULL));
  PetscCall(KSPCreate(PETSC_COMM_SELF, &ksp));
  PetscCall(PetscObjectSetOptions((PetscObject)ksp, db));
  PetscCall(KSPSetOptionsPrefix(ksp, scratch.c_str()));
  PetscCall(KSPGetPC(ksp, &pc));
  auto help = PetscHelpPrintf;
  auto print = PetscVFPrintf;
  g_help_text = &text, PetscHelpPrintf = CollectHelp, PetscVFPrintf = DiscardPrintf;
  // Types the user named but PETSc refuses were refused earlier; here only the names matter.
  PetscCall(PetscPushErrorHandler(PetscIgnoreErrorHandler, NULL));
  PetscErrorCode ierr = KSPSetType(ksp, kt);
  if (!ierr) ierr = PCSetType(pc, pt);
  if (!ierr) ierr = KSPSetFromOptions(ksp);
  PetscCall(PetscPopErrorHandler());
  g_help_text = nullptr, PetscHelpPrintf = help, PetscVFPrintf = print;
  PetscCall(KSPDestroy(&ksp));
  PetscCall(PetscOptionsDestroy(&db));
  const std::string lead = "-" + scratch;
  for (size_t k = text.find(lead); k != std::string::npos; k = text.find(lead, k + 1)) {
    const size_t e = text.find_first_of(" :<\n", k);
    const size_t b = k + lead.size();
    names->push_back(std::string("-") + prefix + text.substr(b, e == std::string::npos ? e : e - b));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The option names a KSP with this prefix reads when set from options, with the Krylov method and
// preconditioner the user's database names (else CG and hypre): PETSc's own -help text of a scratch KSP that
// has a database of its own holding only -help (the user's is neither read nor written). The scratch KSP's
// prefix is its own: PETSc prints an object's help once per prefix and run, and counts the run's real KSP
// as printed. Once per prefix and run.
PetscErrorCode SolverOptionNames(const char *prefix, std::vector<std::string> *names) {
  static std::map<std::string, std::vector<std::string>> known;
  const std::string scratch = std::string("dcflow_help_") + prefix;
  PetscFunctionBeginUser;
  if (!known.count(prefix)) PetscCall(SolverOptionNamesOnce(prefix, scratch, &known[prefix]));
  names->insert(names->end(), known[prefix].begin(), known[prefix].end());
  PetscFunctionReturn(PETSC_SUCCESS);
}

size_t EditDistance(const std::string &a, const std::string &b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, diag + (std::tolower(a[i - 1]) != std::tolower(b[j - 1]))});
      diag = up;
    }
  }
  return d[b.size()];
}

} // namespace

PetscErrorCode OptionSuggest(const std::string &name, std::string *best) {
  std::vector<std::string> names;
  PetscFunctionBeginUser;
  best->clear();
  for (const char *prefix : {"ppe_", "mom_"})
    if (name.rfind(std::string("-") + prefix, 0) == 0) PetscCall(SolverOptionNames(prefix, &names));
  // The solve-time options PETSc reads outside KSPSetFromOptions, which -help does not list.
  for (const char *o : {"ksp_converged_reason", "ksp_view", "ksp_view_pre", "ksp_view_final_residual",
                        "ksp_view_mat", "ksp_view_rhs", "ksp_view_solution", "ksp_view_eigenvalues"})
    for (const char *prefix : {"ppe_", "mom_"})
      if (name.rfind(std::string("-") + prefix, 0) == 0) names.push_back(std::string("-") + prefix + o);
  size_t dmin = std::max<size_t>(3, name.size() / 4) + 1;
  for (const auto &n : names) {
    const size_t d = EditDistance(name, n);
    if (d < dmin) dmin = d, *best = n;
  }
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

// "option -ppe_pc_type X (with -ppe_ksp_type Y)": the option the user set first, the other in force.
PetscErrorCode SolverInForce(KSP ksp, std::string *what) {
  const char *prefix, *kt, *pt;
  char kval[256], pval[256];
  PetscBool kset, pset;
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPGetOptionsPrefix(ksp, &prefix));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(KSPGetType(ksp, &kt));
  PetscCall(PCGetType(pc, &pt));
  // The user's words where given (PCEXOTIC, for one, turns itself into a PCMG).
  PetscCall(PetscOptionsGetString(NULL, prefix, "-ksp_type", kval, sizeof kval, &kset));
  PetscCall(PetscOptionsGetString(NULL, prefix, "-pc_type", pval, sizeof pval, &pset));
  if (kset) kt = kval;
  if (pset) pt = pval;
  const std::string p = std::string("-") + (prefix ? prefix : ""), k = p + "ksp_type " + kt,
                    c = p + "pc_type " + pt;
  if (pset || !kset)
    *what = "option " + c + " (with " + k + ")";
  else
    *what = "option " + k + " (with " + c + ")";
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolverSetUp(KSP ksp, bool grid) {
  // A dense SVD costs O(n^3) per set-up: ~1700 unknowns (the ISPH lock exchange at -sph_dx 0.02) took 14 s
  // a set-up on this machine, 320 unknowns well under a second.
  const PetscInt svd_max = 1000;
  MPI_Comm comm = PetscObjectComm((PetscObject)ksp);
  PetscMPIInt size;
  PC pc;
  Mat P;
  PetscInt n;
  PetscBool mg, svd, server;
  std::string what;
  const char *prefix;
  PetscFunctionBeginUser;
  PetscCall(KSPGetOptionsPrefix(ksp, &prefix));
  PetscCall(SolverInForce(ksp, &what));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(KSPGetOperators(ksp, NULL, &P));
  PetscCall(MatGetSize(P, &n, NULL));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCMG, &mg));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCSVD, &svd));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCMPI, &server));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  // PCMPI hands a sequential program's solves to the other ranks; on more than one it waits for a server that
  // is never started (a hang on 2 ranks).
  DcCheckInput(
      !server || size == 1,
      "%s: the MPI linear-solver server is for sequential programs; dcflow solves in parallel already",
      what.c_str());
  // Multigrid inside another preconditioner (-ppe_ksp_pc_type mg, -ppe_mg_coarse_pc_type mg, ...) gets no
  // hierarchy from us, and PCMG without one segfaults with more than one level: refuse it wherever the
  // prefix's options put it.
  std::vector<std::pair<std::string, std::string>> all;
  PetscCall(OptionsAll(&all));
  const std::string lead = std::string("-") + (prefix ? prefix : ""), top = lead + "pc_type";
  for (const auto &[name, value] : all) {
    const bool pc_type = name.size() > top.size() && name.rfind(lead, 0) == 0 &&
                         name.compare(name.size() - 7, 7, "pc_type") == 0;
    DcCheckInput(
        !pc_type || (value != PCMG && value != PCEXOTIC),
        "option %s %s: multigrid inside another solver has no grid hierarchy here (only %s mg on the "
        "VOF-LES pressure grid has one); try gamg or hypre",
        name.c_str(), value.c_str(), top.c_str());
  }
  DcCheckInput(
      grid || !mg,
      "%s: geometric multigrid needs a grid hierarchy, and this solve has none (its unknowns are not "
      "on a DMDA); try -pc_type gamg or hypre with this prefix",
      what.c_str());
  DcCheckInput(!svd || n <= svd_max,
               "%s: a dense SVD of %lld unknowns is refused above %lld (O(n^3) per set-up); try lu, cholesky "
               "or an AMG",
               what.c_str(), (long long)n, (long long)svd_max);
  Vec x, y, zero;
  PetscCall(MatCreateVecs(P, &x, &y));
  PetscCall(VecDuplicate(x, &zero));
  PetscCall(VecSet(x, 1.0));
  PetscCall(VecSet(zero, 0.0));
  PetscErrorCode code;
  std::string msg;
  PetscCall(CallCatching(
      comm, what.c_str(),
      [&]() -> PetscErrorCode {
        PetscErrorCode ierr = KSPSetUp(ksp);
        if (!ierr) ierr = KSPSetUpOnBlocks(ksp);
        if (!ierr) ierr = PCApply(pc, x, y);
        if (!ierr) {
          // A solve of A y = 0 from y = 0 with PETSc's printing discarded: PETSc reads its solve-time options
          // (-ksp_converged_reason, -ksp_view_*, ...) now, before the driver's unused-option check, and the
          // run's output shows only its real solves.
          auto print = PetscVFPrintf;
          PetscVFPrintf = DiscardPrintf;
          ierr = VecSet(y, 0.0);
          if (!ierr) ierr = KSPSolve(ksp, zero, y);
          PetscVFPrintf = print;
        }
        return ierr;
      },
      &code, &msg));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&zero));
  if (!code) PetscFunctionReturn(PETSC_SUCCESS);
  DcCheckInput(false, "%s: PETSc cannot set this solver up: %s", what.c_str(),
               msg.empty() ? "(no message)" : msg.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MomKspCreate(MPI_Comm comm, KSP *ksp) {
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(comm, ksp));
  PetscCall(KSPSetOptionsPrefix(*ksp, "mom_"));
  PetscCall(KSPSetType(*ksp, KSPBCGS));
  PetscCall(KSPGetPC(*ksp, &pc));
  PetscCall(PCSetType(pc, PCBJACOBI));
  PetscCall(KSPSetTolerances(*ksp, 1e-8, 1e-50, PETSC_DEFAULT, 1000));
  PetscCall(KSPSetInitialGuessNonzero(*ksp, PETSC_TRUE));
  PetscCall(KSPSetFromOptions(*ksp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PpeKspCreate(MPI_Comm comm, KSP *ksp, const char *boomeramg_defaults) {
  PC pc;
  PetscBool hypre;
  PetscFunctionBeginUser;
  PetscCall(KSPCreate(comm, ksp));
  PetscCall(KSPSetOptionsPrefix(*ksp, "ppe_"));
  PetscCall(KSPSetType(*ksp, KSPCG));
  PetscCall(KSPGetPC(*ksp, &pc));
  PetscCall(PetscHasExternalPackage("hypre", &hypre));
  PetscCall(PCSetType(pc, hypre ? PCHYPRE : PCGAMG));
  char htype[64] = "boomeramg";
  PetscBool set;
  PetscCall(PetscOptionsGetString(NULL, "ppe_", "-pc_hypre_type", htype, sizeof htype, &set));
  if (hypre && boomeramg_defaults && !std::strcmp(htype, "boomeramg")) {
    // PCHYPRE has no setters for BoomerAMG's parameters: the defaults reach the object as options from a
    // database of their own (PCSetFromOptions on it), before the user's options are read from theirs.
    PetscOptions db;
    PetscCall(PetscOptionsCreate(&db));
    PetscCall(PetscOptionsInsertString(db, boomeramg_defaults));
    PetscCall(PetscObjectSetOptions((PetscObject)pc, db));
    PetscCall(PCSetFromOptions(pc));
    PetscCall(PetscObjectSetOptions((PetscObject)pc, NULL));
    PetscCall(PetscOptionsDestroy(&db));
  }
  PetscCall(KSPSetNormType(*ksp, KSP_NORM_UNPRECONDITIONED)); // the true residual, not AMG's (notes)
  PetscCall(KSPSetTolerances(*ksp, 1e-8, 1e-50, PETSC_DEFAULT, 500));
  PetscCall(KSPSetInitialGuessNonzero(*ksp, PETSC_TRUE));
  PetscCall(KSPSetFromOptions(*ksp));
  PetscCall(SolverFitDefaults(*ksp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolverFitDefaults(KSP ksp) {
  const char *prefix;
  PetscBool user, preonly;
  PetscFunctionBeginUser;
  PetscCall(KSPGetOptionsPrefix(ksp, &prefix));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-ksp_norm_type", &user));
  // Read from the object: KSPGetNormType would resolve the norm, and fail on the very choice checked here.
  const KSPNormType norm = ksp->normtype;
  bool supported = norm == KSP_NORM_DEFAULT;
  for (int side = 0; side < PC_SIDE_MAX && !supported; ++side)
    if (ksp->pc_side == PC_SIDE_DEFAULT || ksp->pc_side == side)
      supported = ksp->normsupporttable[norm][side] > 0;
  if (!user && !supported) PetscCall(KSPSetNormType(ksp, KSP_NORM_DEFAULT));
  PetscCall(
      PetscObjectTypeCompareAny((PetscObject)ksp, &preonly, KSPPREONLY, KSPNONE, "")); // one type, two names
  PetscCall(PetscOptionsHasName(NULL, prefix, "-ksp_initial_guess_nonzero", &user));
  if (preonly && !user) PetscCall(KSPSetInitialGuessNonzero(ksp, PETSC_FALSE));
  PetscBool guess;
  PetscCall(KSPGetInitialGuessNonzero(ksp, &guess));
  DcCheckInput(!preonly || !guess,
               "option -%sksp_initial_guess_nonzero: -%sksp_type preonly applies the preconditioner once and "
               "takes no initial guess (richardson iterates from one)",
               prefix, prefix);
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
