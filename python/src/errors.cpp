// posegeo's C++ exceptions as Python exceptions, with the CLI's messages:
// InputError -> posegeo.FormatError (str "FILE:LINE: message", .file, .line,
// .message), UsageError (any std::invalid_argument) -> ValueError.
#include <pybind11/eval.h>

#include "bindings.hpp"
#include "posegeo/core/error.hpp"

namespace posegeo::python {

namespace {

// Defined in Python so that it behaves like any Python exception (pickles,
// can be raised and caught from Python with the same attributes).
constexpr const char* kFormatErrorSource = R"PY(
class FormatError(Exception):
    """Bad input data: a skeleton or motion file that cannot be read.

    ``str(e)`` is ``"FILE:LINE: message"`` (``"FILE: message"`` when there is no
    line, just ``message`` when there is no file), as the ``posegeo`` command
    prints it after ``posegeo: ``.

    Attributes:
        file: the file the problem is in ('' when none).
        line: its 1-based line number (0 when none).
        message: what is wrong, without the file and line.
    """

    def __init__(self, message, file="", line=0):
        self.message = str(message)
        self.file = str(file)
        self.line = int(line)
        if self.file and self.line > 0:
            text = "%s:%d: %s" % (self.file, self.line, self.message)
        elif self.file:
            text = "%s: %s" % (self.file, self.message)
        else:
            text = self.message
        super().__init__(text)

    def __reduce__(self):
        return (type(self), (self.message, self.file, self.line))
)PY";

// The message's bytes as str. The library keeps messages valid UTF-8, but a
// file name need not be: undecodable bytes become \xNN escapes instead of
// turning a FormatError into a UnicodeDecodeError.
py::str text(const std::string& s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace");
  if (!o) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

}  // namespace

void init_errors(py::module_& m) {
  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["__name__"] = "posegeo";
  py::exec(kFormatErrorSource, scope);
  py::object format_error = scope["FormatError"];
  format_error.attr("__module__") = "posegeo";
  m.attr("FormatError") = format_error;

  // Keep only a borrowed pointer: the module keeps the class alive.
  static PyObject* format_error_type = format_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(format_error_type)(text(e.message()), text(e.file()), e.line());
      PyErr_SetObject(format_error_type, exc.ptr());
    } catch (const std::invalid_argument& e) {  // UsageError and the library's argument checks
      PyErr_SetObject(PyExc_ValueError, text(e.what()).ptr());
    }
  });
}

}  // namespace posegeo::python
