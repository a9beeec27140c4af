#pragma once
// softloop-run's progress: on a terminal one status line rewritten in place (carriage return, erase to the
// end of the line); in a log or a pipe one line per update. Lines that must stay (a phase starts or ends) are
// written with print(), which first ends a status line in progress.

#include <ostream>
#include <string>

namespace softloop::orchestrate {

class ProgressLine {
 public:
  ProgressLine(std::ostream* out, bool in_place) : out_(out), in_place_(in_place) {}

  // Replaces the status line (in place) or writes it as a new line.
  void status(const std::string& line) {
    if (!out_) return;
    if (in_place_) {
      *out_ << '\r' << line << "\033[K" << std::flush;
      open_ = true;
    } else {
      *out_ << line << std::endl;
    }
  }
  // Writes a line that stays.
  void print(const std::string& line) {
    if (!out_) return;
    if (open_) *out_ << '\n';
    open_ = false;
    *out_ << line << std::endl;
  }

 private:
  std::ostream* out_;
  bool in_place_;
  bool open_ = false;  // a status line is on the screen without its newline
};

}  // namespace softloop::orchestrate
