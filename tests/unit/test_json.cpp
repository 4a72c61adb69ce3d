// The summary.json builder (common/output.hpp Json): insertion order, a repeated key replaced in place,
// nested objects, string escapes, NaN/inf as null, doubles at round-trip precision and an indented text; and
// the build information every output names (common/version.hpp).
#include "common/output.hpp"
#include "common/version.hpp"
#include "unit/check.hpp"
#include <cmath>
#include <cstdlib>
#include <string>

using namespace dcflow;

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  Json inner;
  inner.Int("nx", 200).Num("dx", 0.01);
  Json j;
  j.Str("method", "les").Num("third", 1.0 / 3.0).Num("sum", 0.1 + 0.2).Num("nan", NAN).Num("inf", INFINITY);
  j.Int("big", 1234567890123LL).Bool("ok", true).Null("none").Obj("grid", inner);
  j.StrList("effects", {"gravity", "a \"quoted\"\tname"}).Raw("raw", "[1, 2]").Raw("not_json", "{oops");
  j.Num("third", 2.5); // replaced where it stands
  const std::string t = j.Text();
  std::printf("%s\n", t.c_str());
  CHECK(t.find("{\n  \"method\": \"les\",\n  \"third\": 2.5,\n  \"sum\": ") == 0); // indented, order kept
  // 0.1 + 0.2 read back exactly (%.10g wrote 0.3).
  const size_t s = t.find("\"sum\": ") + 7;
  CHECK(std::strtod(t.c_str() + s, nullptr) == 0.1 + 0.2);
  CHECK(t.find("\"nan\": null") != std::string::npos);
  CHECK(t.find("\"inf\": null") != std::string::npos);
  CHECK(t.find("\"big\": 1234567890123") != std::string::npos);
  CHECK(t.find("\"ok\": true") != std::string::npos);
  CHECK(t.find("\"none\": null") != std::string::npos);
  CHECK(t.find("\"grid\": {\n    \"nx\": 200,\n    \"dx\": 0.01\n  }") != std::string::npos);
  CHECK(t.find("\"a \\\"quoted\\\"\\tname\"") != std::string::npos);
  CHECK(t.find("\"raw\": [\n    1,\n    2\n  ]") != std::string::npos);
  CHECK(t.find("\"not_json\": \"{oops\"") != std::string::npos);
  CHECK(t.find("\"third\"", t.find("\"third\"") + 1) == std::string::npos); // once
  CHECK(Json::Quote("a\"b\n") == "\"a\\\"b\\n\"");
  const BuildInfo &b = Build();
  std::printf("dcflow %s, commit %s%s, %s, %s\n", b.version.c_str(), b.git_commit.c_str(),
              b.git_dirty ? " (dirty)" : "", b.build_type.c_str(), b.compiler.c_str());
  CHECK(!b.version.empty() && b.version[0] >= '0' && b.version[0] <= '9');
  CHECK(!b.git_commit.empty() && !b.build_type.empty() && !b.compiler.empty());
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
