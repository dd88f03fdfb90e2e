#pragma once
// The rows file (docs/cli.md, `matrix --labels`, knn's PREFIX.rows.tsv): one line
// per row of a matrix or k-NN database, header `row file index time trial label`.
// `file` is absolute or relative to the TSV's own folder, so a page made in
// another folder still finds the motions. This is the one writer and the one
// reader of that file: every command, Python and the experiments go through it.
#include <string>
#include <string_view>
#include <vector>

#include "posegeo/dataset/pose_set.hpp"

namespace posegeo {

struct RowLabel {
  std::string file;   // as a path usable from the current folder (resolved by read_rows_tsv)
  long index = 0;     // 0-based frame index in that file as stored
  double time = 0;    // seconds
  std::string trial;  // the file's trial name (16_35)
  std::string label;  // a class label, or ""
};

inline constexpr std::string_view kRowsHeader = "row\tfile\tindex\ttime\ttrial\tlabel";

// A name that goes into a TSV may not hold TAB, CR or LF (they would split its
// row): UsageError naming it and `what` ("file name", "label") otherwise.
void check_tsv_field(std::string_view value, std::string_view what);

// The rows of `set` as a rows file to be written at `tsv_path`: `file` relative
// to that path's folder (empty path: the current folder). Labels are checked
// with check_tsv_field.
std::string rows_tsv(const PoseSet& set, const std::string& tsv_path = {});
// The same from plain rows (RowLabel::file as usable from the current folder).
std::string rows_tsv(const std::vector<RowLabel>& rows, const std::string& tsv_path = {});
// The rows of a PoseSet as RowLabels.
std::vector<RowLabel> row_labels(const PoseSet& set);

// Reads a rows file; each `file` comes back usable from the current folder
// (relative ones resolved against the TSV's folder). InputError naming the file
// and line on a wrong header, a short row, a row out of order or a bad number.
std::vector<RowLabel> read_rows_tsv(const std::string& path);
// The same from the text of such a file at `path`.
std::vector<RowLabel> parse_rows_tsv(std::string_view text, const std::string& path);

}  // namespace posegeo
