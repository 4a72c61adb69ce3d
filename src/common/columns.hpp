// The columns of diagnostics.csv: name, unit and meaning of every column any method writes, in one table. The
// driver refuses to write a column that is not here, `dcflow -diagnostics_columns` prints the table (the
// README's column dictionary is generated from it: scripts/columns.py), and summary.json carries the unit of
// each column the run wrote.
#pragma once
#include <string>
#include <vector>

namespace dcflow {

struct Column {
  const char *name, *unit, *meaning;
  // A property of the state, interpolated in a row between two steps; otherwise of the step (its dt, its
  // iterations, a count so far), taken from the step that passed the row's time.
  bool state = false;
};

const std::vector<Column> &DiagnosticsColumns();
const Column *FindColumn(const std::string &name);
// The table as markdown (the README's block).
std::string ColumnsMarkdown();

} // namespace dcflow
