// Where the CMU data is, and its manifest.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"
#include "posegeo/dataset/data_path.hpp"

namespace posegeo::python {

void init_data(py::module_& m) {
  m.def(
      "find_data_dir",
      [](std::optional<std::filesystem::path> dir) {
        std::optional<std::string> d;
        if (dir) d = dir->string();
        return find_data_dir(d);
      },
      py::arg("explicit_dir") = py::none(),
      R"doc(find_data_dir(explicit_dir=None) -> str

The CMU data folder, as the CLI finds it: `explicit_dir` when given (it must
exist), else the first of $POSEGEO_DATA, ./data/cmu, ../shared/data/cmu
(relative to the current directory) that holds a manifest.tsv.
Raises FormatError listing what was tried when none does.)doc");

  m.def(
      "read_manifest",
      [](const std::filesystem::path& dir) {
        std::vector<ManifestEntry> entries = read_manifest(dir.string());
        py::list out;
        for (const ManifestEntry& e : entries) {
          py::dict d;
          d["trial"] = e.trial;
          d["subject"] = e.subject;
          d["file"] = e.file;
          d["asf"] = e.asf;
          d["frames"] = e.frames;
          d["label"] = e.label;
          d["description"] = e.description;
          d["fps"] = e.fps;
          out.append(d);
        }
        return out;
      },
      py::arg("data_dir"),
      R"doc(read_manifest(data_dir) -> list[dict]

The rows of DATA_DIR/manifest.tsv as dicts (trial, subject, file, asf, frames,
label, description, fps); `file` and `asf` are relative to `data_dir`.)doc");
}

}  // namespace posegeo::python
