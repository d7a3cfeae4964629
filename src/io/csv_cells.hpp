// The cells of CSV lines, shared by the readers of recordings, positions
// and arrival times: line limits, comments, cell checks and their errors.
#ifndef BODYSCHEMA_SRC_IO_CSV_CELLS_HPP_
#define BODYSCHEMA_SRC_IO_CSV_CELLS_HPP_

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace bodyschema::csv {

// The file at `path` opened for reading (binary), or nullptr for "-", which
// means standard input. InputError "PATH: cannot open file".
std::unique_ptr<std::istream> OpenInput(const std::string& path);
// How messages name the input: "<stdin>" for "-", else the path.
std::string InputName(const std::string& path);

std::string Trim(std::string_view s);
// Reads the next line that is neither blank nor a comment (a UTF-8
// byte-order mark at the start of the file is dropped); false at the end.
// Lines longer than kMaxLineBytes are an InputError.
bool NextDataLine(std::istream& in, std::string* line, int64_t* line_number,
                  const std::string& file);
// A cell as an error message quotes it: at most 40 bytes of it.
std::string Echo(const std::string& cell);
// The cells of a data line, each checked to be at most kMaxCellBytes.
std::vector<std::string> Cells(const std::string& line, const std::string& file, int64_t number);
// A header cell in quotes is an error: the readers do not unquote.
void RejectQuotedHeader(const std::vector<std::string>& header, const std::string& file,
                        int64_t line);
// A finite decimal number, or InputError naming the place and `what`; a NaN
// or infinite cell's message ends with `gap_hint`.
double ParseCell(const std::string& cell, const std::string& file, int64_t line, int column,
                 const std::string& what, const char* gap_hint = "gaps are not supported");
// "too few/too many cells: N where the header has M".
void CheckCellCount(const std::vector<std::string>& cells, size_t expected,
                    const std::string& file, int64_t line);
// Sensor names non-empty and distinct; columns counted from first_column + 1.
void CheckNames(const std::vector<std::string>& names, size_t first_column,
                const std::string& file, int64_t line);

}  // namespace bodyschema::csv

#endif  // BODYSCHEMA_SRC_IO_CSV_CELLS_HPP_
