#include "src/io/urscript.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <regex>

#include "src/core/types.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

bool IsPrintableAscii(std::string_view s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

// One line's tokens: a cursor over the text with the line number for errors.
class LineReader {
 public:
  LineReader(std::string_view text, std::string where) : text_(text), where_(std::move(where)) {}

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(where_ + ": " + what); }
  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool AtEnd() {
    SkipSpace();
    return pos_ >= text_.size() || text_[pos_] == '#';  // a trailing comment ends the line
  }
  bool Accept(char c) {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void Expect(char c, const std::string& context) {
    if (!Accept(c)) Fail(std::string("expected '") + c + "' " + context + Near());
  }
  std::string Identifier() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      ++pos_;
    }
    return std::string(text_.substr(start, pos_ - start));
  }
  // An identifier followed by '=' (a keyword argument), or nothing (the cursor is restored).
  std::optional<std::string> Keyword() {
    const std::size_t saved = pos_;
    SkipSpace();
    if (pos_ < text_.size() && std::isalpha(static_cast<unsigned char>(text_[pos_]))) {
      std::string name = Identifier();
      if (Accept('=')) return name;
    }
    pos_ = saved;
    return std::nullopt;
  }
  bool PeekNumber() {
    SkipSpace();
    if (pos_ >= text_.size()) return false;
    const char c = text_[pos_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
  }
  double Number(const std::string& what) {
    SkipSpace();
    std::size_t start = pos_;
    if (pos_ < text_.size() && text_[pos_] == '+') start = ++pos_;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text_.data() + start, text_.data() + text_.size(), value,
                                           std::chars_format::general);
    if (ec != std::errc() || end == text_.data() + start) {
      Fail("expected a number for " + what + Near());
    }
    pos_ = end - text_.data();
    if (!std::isfinite(value)) Fail(what + " is not a finite number");
    return value;
  }
  std::string StringLiteral() {
    Expect('"', "to open a string");
    std::string out;
    while (pos_ < text_.size() && text_[pos_] != '"') out += text_[pos_++];
    if (pos_ >= text_.size()) Fail("unterminated string");
    ++pos_;
    return out;
  }
  std::string Near() const {
    if (pos_ >= text_.size()) return " at the end of the line";
    return " near '" + std::string(text_.substr(pos_, 12)) + "'";
  }

 private:
  std::string_view text_;
  std::string where_;
  std::size_t pos_ = 0;
};

// A move's a, v, t, r after its target: positional or keyword (", a=1.2"), each once, up to the
// closing parenthesis (not consumed).
void ParseMoveArguments(LineReader& in, const std::string& command, const std::string& target,
                        MoveParameters* move) {
  double* positional[] = {&move->a, &move->v, &move->t, &move->r};
  const char* names[] = {"a", "v", "t", "r"};
  bool given[4] = {false, false, false, false};
  int next_positional = 0;
  bool keywords_started = false;
  while (in.Accept(',')) {
    if (auto key = in.Keyword()) {
      keywords_started = true;
      int k = 0;
      while (k < 4 && *key != names[k]) ++k;
      if (k == 4) in.Fail(command + " has no argument '" + *key + "' (a, v, t, r)");
      if (given[k]) in.Fail(command + " argument '" + *key + "' is given twice");
      *positional[k] = in.Number(*key);
      given[k] = true;
    } else {
      if (keywords_started) in.Fail("a positional " + command + " argument follows a keyword one");
      if (next_positional == 4) {
        in.Fail(command + " takes at most 5 arguments (" + target + ", a, v, t, r)");
      }
      *positional[next_positional] = in.Number(names[next_positional]);
      given[next_positional++] = true;
    }
  }
}

ScriptStep ParseMovej(LineReader& in) {
  ScriptStep step;
  step.kind = ScriptStep::Kind::kMovej;
  step.move = {kUrScriptDefaultA, kUrScriptDefaultV, 0.0, 0.0};
  in.SkipSpace();
  if (!in.Accept('[')) {
    in.Fail(
        "movej needs a list of 6 joint positions in radians, [q1, ..., q6] (pose targets "
        "p[...] are not supported)" +
        in.Near());
  }
  for (int i = 0; i < kArmJoints; ++i) {
    if (i > 0) in.Expect(',', "between joint positions (movej needs 6)");
    step.q[i] = in.Number("joint " + std::to_string(i + 1));
  }
  if (!in.Accept(']')) in.Fail("movej needs exactly 6 joint positions" + in.Near());
  ParseMoveArguments(in, "movej", "q", &step.move);
  in.Expect(')', "to close movej");
  if (!(step.move.a > 0)) in.Fail("movej a must be > 0");
  if (!(step.move.v > 0)) in.Fail("movej v must be > 0");
  if (step.move.t < 0) in.Fail("movej t must be >= 0");
  if (step.move.r < 0) in.Fail("movej r must be >= 0");
  return step;
}

// movel(p[x, y, z, rx, ry, rz], a, v, t, r): a, v in m/s^2 and m/s; t and r must be 0 (a task
// program's lines stop at their targets).
ScriptStep ParseMovel(LineReader& in) {
  ScriptStep step;
  step.kind = ScriptStep::Kind::kMovel;
  step.move = {1.2, 0.25, 0.0, 0.0};  // URScript's movel defaults
  in.SkipSpace();
  if (!in.Accept('p') || !in.Accept('[')) {
    in.Fail("movel needs a pose p[x, y, z, rx, ry, rz] (metres, rotation vector)" + in.Near());
  }
  for (int i = 0; i < 6; ++i) {
    if (i > 0) in.Expect(',', "between the pose's numbers (movel's pose has 6)");
    step.pose[i] = in.Number("pose number " + std::to_string(i + 1));
  }
  if (!in.Accept(']')) in.Fail("movel's pose needs exactly 6 numbers" + in.Near());
  ParseMoveArguments(in, "movel", "pose", &step.move);
  in.Expect(')', "to close movel");
  if (!(step.move.a > 0)) in.Fail("movel a must be > 0");
  if (!(step.move.v > 0)) in.Fail("movel v must be > 0");
  if (step.move.t != 0) in.Fail("movel t must be 0 (urplan certifies lines run at their speed)");
  if (step.move.r != 0)
    in.Fail("movel r must be 0 (urplan certifies lines that stop at their end)");
  return step;
}

ScriptStep ParseStatement(LineReader& in) {
  const std::string command = in.Identifier();
  if (command.empty()) in.Fail("expected a command" + in.Near());
  if (command != "movej" && command != "sleep" && command != "textmsg" && command != "movel" &&
      command != "set_tool_digital_out" && command != "set_digital_out") {
    in.Fail("unknown command '" + command +
            "' (urplan reads movej, movel, sleep, textmsg, set_tool_digital_out, "
            "set_digital_out)");
  }
  in.Expect('(', "after " + command);
  ScriptStep step;
  if (command == "movej") {
    step = ParseMovej(in);
  } else if (command == "movel") {
    step = ParseMovel(in);
  } else if (command == "set_tool_digital_out" || command == "set_digital_out") {
    step.kind = ScriptStep::Kind::kOutput;
    step.tool_output = command == "set_tool_digital_out";
    const double pin = in.Number(command + "'s output number");
    if (pin != std::floor(pin) || pin < 0 || pin > (step.tool_output ? 1 : 7)) {
      in.Fail(command + ": output " + ScriptNumber(pin) + " does not exist (0 to " +
              (step.tool_output ? "1" : "7") + ")");
    }
    step.pin = static_cast<int>(pin);
    in.Expect(',', "after " + command + "'s output number");
    const std::string value = in.Identifier();
    if (value != "True" && value != "False") in.Fail(command + " needs True or False" + in.Near());
    step.value = value == "True";
    in.Expect(')', "to close " + command);
  } else if (command == "sleep") {
    step.kind = ScriptStep::Kind::kSleep;
    step.seconds = in.Number("sleep's seconds");
    if (step.seconds < 0) in.Fail("sleep needs seconds >= 0");
    in.Expect(')', "to close sleep");
  } else {
    step.kind = ScriptStep::Kind::kTextmsg;
    do {
      in.SkipSpace();
      if (in.PeekNumber()) {
        step.text += ScriptNumber(in.Number("textmsg"));
      } else {
        step.text += in.StringLiteral();
      }
    } while (in.Accept(','));
    in.Expect(')', "to close textmsg");
  }
  if (!in.AtEnd()) in.Fail("unexpected text after the statement" + in.Near());
  return step;
}

}  // namespace

bool IsValidProgramName(std::string_view name) {
  if (name.empty() || name.size() > 31) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (const char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

std::string ScriptNumber(double x) {
  if (!std::isfinite(x)) throw InputError("URScript has no literal for a non-finite number");
  if (x == 0.0) return "0";  // also -0
  char buf[512];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  if (ec != std::errc()) throw std::runtime_error("number formatting failed");
  return std::string(buf, end);
}

std::vector<std::string> PayloadSaveLines() {
  return {"urplan_tool_mass = get_target_payload()", "urplan_tool_cog = get_target_payload_cog()"};
}

std::string PayloadLine(double mass, const Eigen::Vector3d& cog) {
  const std::string m = "(" + ScriptNumber(mass) + ")";
  std::string out = "set_target_payload(urplan_tool_mass + " + m + ", [";
  for (int i = 0; i < 3; ++i) {
    out += std::string(i ? ", " : "") + "(urplan_tool_cog[" + std::to_string(i) +
           "] * urplan_tool_mass + (" + ScriptNumber(cog[i]) + ") * " + m +
           ") / (urplan_tool_mass + " + m + ")";
  }
  return out + "])";
}

std::vector<GuardLine> StartGuardLines(const JointVector& start, double tolerance) {
  std::string q;
  for (int i = 0; i < kArmJoints; ++i) q += (i ? ", " : "") + ScriptNumber(start[i]);
  const std::string tol = ScriptNumber(tolerance);
  return {
      {0, "urplan_start = [" + q + "]"},
      {0, "urplan_tolerance = " + tol},
      {0, "urplan_actual = get_actual_joint_positions()"},
      {0, "urplan_joint = 0"},
      {0, "while urplan_joint < 6:"},
      {1, "urplan_off = norm(urplan_actual[urplan_joint] - urplan_start[urplan_joint])"},
      {1, "if urplan_off > urplan_tolerance:"},
      {2,
       "popup(str_cat(str_cat(str_cat(\"urplan: the arm is not at the verified start: joint \", "
       "urplan_joint + 1), str_cat(\" is \", urplan_off)), \" rad from it (tolerance " +
           tol +
           " rad); move the arm to the first movej target and run the program again\"), "
           "title=\"urplan start guard\", warning=False, error=True, blocking=True)"},
      {2, "halt"},
      {1, "end"},
      {1, "urplan_joint = urplan_joint + 1"},
      {0, "end"},
  };
}

std::string FollowTubeHeader(const FollowTube& t, const FollowRadii& radii) {
  double least = radii.radius.empty() ? t.tube : radii.radius.front(), most = least;
  for (const double r : radii.radius) {
    least = std::min(least, r);
    most = std::max(most, r);
  }
  char prose[160];
  std::snprintf(prose, sizeof prose, "%.4f to %.4f rad", least, most);
  return std::string(kFollowTubeHeader) + "tube=" + ScriptNumber(t.tube) +
         " silence=" + ScriptNumber(t.silence) + " stop_deadline=" + ScriptNumber(t.stop_deadline) +
         " decel=" + ScriptNumber(t.decel) +
         "; send --follow stops the program when the arm leaves the tube, and what it sweeps "
         "until it stands still (a reaction of silence + 2 stop deadlines, then stopj(decel)) is "
         "certified around every segment: radii " +
         prose;
}

std::optional<FollowTube> HeaderFollowTube(const std::vector<std::string>& comments) {
  std::optional<FollowTube> found;
  for (const std::string& c : comments) {
    if (c.rfind(kFollowTubeHeader, 0) != 0) continue;
    if (found) throw InputError("the header has more than one follow_tube line");
    std::string_view rest = std::string_view(c).substr(kFollowTubeHeader.size());
    rest = rest.substr(0, rest.find(';'));
    FollowTube t;
    const std::pair<const char*, double*> keys[] = {{"tube=", &t.tube},
                                                    {"silence=", &t.silence},
                                                    {"stop_deadline=", &t.stop_deadline},
                                                    {"decel=", &t.decel}};
    for (const auto& [key, value] : keys) {
      const std::string_view k(key);
      if (rest.rfind(k, 0) != 0) {
        throw InputError(
            "the header's follow_tube line does not read 'follow_tube: tube=T "
            "silence=S stop_deadline=D decel=A': " +
            c);
      }
      rest.remove_prefix(k.size());
      const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), *value);
      if (ec != std::errc()) {
        throw InputError("the header's follow_tube line has no number after '" + std::string(k) +
                         "': " + c);
      }
      rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
      if (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    }
    if (!rest.empty())
      throw InputError("the header's follow_tube line has more than it should: " + c);
    if (const std::string why = FollowTubeProblem(t); !why.empty()) {
      throw InputError("the header's follow_tube line: " + why + ": " + c);
    }
    found = t;
  }
  return found;
}

std::optional<double> HeaderStartTolerance(const std::vector<std::string>& comments) {
  std::optional<double> found;
  for (const std::string& c : comments) {
    if (c.rfind(kStartGuardHeader, 0) != 0) continue;
    if (found) throw InputError("the header has more than one start_guard line");
    const std::string_view rest = std::string_view(c).substr(kStartGuardHeader.size());
    if (rest.rfind("none", 0) == 0) {
      found = 0.0;
      continue;
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
    if (ec != std::errc() ||
        std::string_view(end, rest.data() + rest.size() - end).rfind(" rad", 0) != 0 ||
        !(value > 0)) {
      throw InputError(
          "the header's start_guard line is neither 'start_guard: T rad' nor "
          "'start_guard: none': " +
          c);
    }
    found = value;
  }
  return found;
}

std::string WriteUrScript(const UrProgram& program) {
  const bool wrapped = !program.name.empty();
  if (wrapped && !IsValidProgramName(program.name)) {
    throw InputError("program name '" + program.name +
                     "' is not [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  const std::string indent = wrapped ? "  " : "";
  std::string out;
  if (wrapped) out += "def " + program.name + "():\n";
  for (const std::string& c : program.comments) {
    if (!IsPrintableAscii(c)) throw InputError("a comment is not printable ASCII: " + c);
    out += indent + "# " + c + "\n";
  }
  for (const ScriptStep& s : program.steps) {
    out += indent;
    switch (s.kind) {
      case ScriptStep::Kind::kMovej: {
        out += "movej([";
        for (int i = 0; i < kArmJoints; ++i) out += (i ? ", " : "") + ScriptNumber(s.q[i]);
        out += "], a=" + ScriptNumber(s.move.a) + ", v=" + ScriptNumber(s.move.v) +
               ", t=" + ScriptNumber(s.move.t) + ", r=" + ScriptNumber(s.move.r) + ")";
        break;
      }
      case ScriptStep::Kind::kMovel: {
        out += "movel(p[";
        for (int i = 0; i < 6; ++i) out += (i ? ", " : "") + ScriptNumber(s.pose[i]);
        out += "], a=" + ScriptNumber(s.move.a) + ", v=" + ScriptNumber(s.move.v) + ", t=0, r=0)";
        break;
      }
      case ScriptStep::Kind::kOutput:
        out += std::string(s.tool_output ? "set_tool_digital_out(" : "set_digital_out(") +
               std::to_string(s.pin) + ", " + (s.value ? "True" : "False") + ")";
        break;
      case ScriptStep::Kind::kPayloadSave:
        out += PayloadSaveLines()[s.text == "cog" ? 1 : 0];
        break;
      case ScriptStep::Kind::kPayload:
        if (!(s.payload_mass > 0) || !s.payload_cog.allFinite()) {
          throw InputError("a payload needs a mass > 0 kg and a finite centre of gravity");
        }
        out += PayloadLine(s.payload_mass, s.payload_cog);
        break;
      case ScriptStep::Kind::kPayloadRestore:
        out += std::string(kPayloadRestoreLine);
        break;
      case ScriptStep::Kind::kMarker:
        if (!IsPrintableAscii(s.text)) throw InputError("a step marker is not printable ASCII");
        out += "# " + std::string(kStepMarker) + s.text;
        break;
      case ScriptStep::Kind::kSleep: {
        std::string n = ScriptNumber(s.seconds);
        if (n.find('.') == std::string::npos) n += ".0";  // sleep(2.0), as the report wrote
        out += "sleep(" + n + ")";
        break;
      }
      case ScriptStep::Kind::kTextmsg:
        if (!IsPrintableAscii(s.text) || s.text.find('"') != std::string::npos) {
          throw InputError("textmsg text must be printable ASCII without '\"'");
        }
        out += "textmsg(\"" + s.text + "\")";
        break;
      case ScriptStep::Kind::kStartGuard: {
        if (!(s.tolerance > 0 && s.tolerance <= kMaxStartTolerance)) {
          throw InputError("the start guard's tolerance must be in (0, " +
                           ScriptNumber(kMaxStartTolerance) + "] rad");
        }
        const std::vector<GuardLine> lines = StartGuardLines(s.q, s.tolerance);
        for (std::size_t k = 0; k < lines.size(); ++k) {
          if (k > 0) out += "\n" + indent;
          out += std::string(2 * lines[k].level, ' ') + lines[k].text;
        }
        break;
      }
    }
    out += "\n";
  }
  if (wrapped) out += "end\n";
  return out;
}

UrProgram ParseUrScript(std::string_view text, const std::string& source) {
  UrProgram program;
  enum class State { kBefore, kInside, kAfter } state = State::kBefore;
  bool seen_statement = false;
  int number = 0;
  // The start guard being read: its first line (the start), then the tolerance, then the rest,
  // which must be exactly the lines StartGuardLines writes.
  enum class Guard { kNone, kTolerance, kBody, kDone } guard = Guard::kNone;
  ScriptStep guard_step;
  std::string guard_first;  // the start's line as written
  std::vector<GuardLine> guard_lines;
  std::size_t guard_next = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = source + ":" + std::to_string(number);
    for (const char c : line) {
      if (static_cast<unsigned char>(c) > 0x7e || (c < 0x20 && c != '\t')) {
        throw InputError(where + ": not a plain ASCII line (URScript files are ASCII)");
      }
    }
    LineReader in(line, where);
    if (in.AtEnd()) {
      // A blank line or a comment; comments before the first statement form the header.
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos && state != State::kAfter) {
        std::string_view c = line.substr(hash + 1);
        if (!c.empty() && c.front() == ' ') c.remove_prefix(1);
        if (seen_statement && c.rfind(kStepMarker, 0) == 0) {
          ScriptStep marker;
          marker.kind = ScriptStep::Kind::kMarker;
          marker.text = std::string(c.substr(kStepMarker.size()));
          marker.line = number;
          program.steps.push_back(std::move(marker));
        } else if (!seen_statement) {
          program.comments.emplace_back(c);
        }
      }
      continue;
    }
    if (state == State::kAfter) in.Fail("text after the program's 'end'");
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) {
      trimmed.remove_prefix(1);
    }
    while (!trimmed.empty() && (trimmed.back() == ' ' || trimmed.back() == '\t')) {
      trimmed.remove_suffix(1);
    }
    if (guard == Guard::kTolerance) {
      LineReader t(trimmed, where);
      if (t.Identifier() != "urplan_tolerance" || !t.Accept('=')) {
        in.Fail("the start guard was edited: expected 'urplan_tolerance = RAD' after its start");
      }
      guard_step.tolerance = t.Number("the start guard's tolerance");
      if (!t.AtEnd()) t.Fail("unexpected text after the start guard's tolerance" + t.Near());
      if (!(guard_step.tolerance > 0 && guard_step.tolerance <= kMaxStartTolerance)) {
        in.Fail("the start guard's tolerance must be in (0, " + ScriptNumber(kMaxStartTolerance) +
                "] rad");
      }
      guard_lines = StartGuardLines(guard_step.q, guard_step.tolerance);
      if (guard_first != guard_lines[0].text || trimmed != guard_lines[1].text) {
        in.Fail("the start guard was edited: its start and tolerance must read '" +
                guard_lines[0].text + "' and '" + guard_lines[1].text + "'");
      }
      guard = Guard::kBody;
      guard_next = 2;
      continue;
    }
    if (guard == Guard::kBody) {
      if (trimmed != guard_lines[guard_next].text) {
        in.Fail("the start guard was edited: expected '" + guard_lines[guard_next].text + "'");
      }
      if (++guard_next == guard_lines.size()) {
        program.steps.push_back(guard_step);
        guard = Guard::kDone;
      }
      continue;
    }
    // A task program's payload statements: exactly as PayloadSaveLines, PayloadLine and
    // kPayloadRestoreLine write them.
    if (const std::vector<std::string> save = PayloadSaveLines();
        trimmed == save[0] || trimmed == save[1] || trimmed == kPayloadRestoreLine ||
        trimmed.rfind("set_target_payload(urplan_tool_mass + (", 0) == 0) {
      if (state != State::kInside) in.Fail("a payload statement outside 'def NAME():' ... 'end'");
      ScriptStep step;
      step.line = number;
      if (trimmed == save[0] || trimmed == save[1]) {
        step.kind = ScriptStep::Kind::kPayloadSave;
        step.text = trimmed == save[0] ? "mass" : "cog";
      } else if (trimmed == kPayloadRestoreLine) {
        step.kind = ScriptStep::Kind::kPayloadRestore;
      } else {
        step.kind = ScriptStep::Kind::kPayload;
        if (trimmed.size() > 4000) in.Fail("a payload statement longer than urplan writes");
        // The numbers, then the line rebuilt from them must be the line.
        static const std::regex mass(R"(^set_target_payload\(urplan_tool_mass \+ \(([^()]*)\), )");
        std::match_results<std::string_view::const_iterator> m;
        bool ok = std::regex_search(trimmed.begin(), trimmed.end(), m, mass);
        auto number = [](const std::string& t, double* x) {
          const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), *x);
          return ec == std::errc() && end == t.data() + t.size();
        };
        ok = ok && number(m[1].str(), &step.payload_mass);
        for (int i = 0; ok && i < 3; ++i) {
          const std::regex cog("urplan_tool_cog\\[" + std::to_string(i) +
                               "\\] \\* urplan_tool_mass \\+ \\(([^()]*)\\) \\* ");
          ok = std::regex_search(trimmed.begin(), trimmed.end(), m, cog) &&
               number(m[1].str(), &step.payload_cog[i]);
        }
        if (!ok || !(step.payload_mass > 0) ||
            PayloadLine(step.payload_mass, step.payload_cog) != trimmed) {
          in.Fail("a payload statement urplan did not write (an attach's reads '" +
                  PayloadLine(1, Eigen::Vector3d(0.01, 0.02, 0.03)) +
                  "' with the part's mass and centre of gravity)");
        }
      }
      seen_statement = true;
      program.steps.push_back(step);
      continue;
    }
    if (LineReader word(trimmed, where); word.Identifier() == "urplan_start") {
      if (guard != Guard::kNone) in.Fail("a second start guard (a program has one, first)");
      if (state != State::kInside) {
        in.Fail(
            "a start guard outside 'def NAME():' ... 'end' (the controller would run each of "
            "its lines on its own, not as one check)");
      }
      for (const ScriptStep& s : program.steps) {
        if (s.kind == ScriptStep::Kind::kMovej) {
          in.Fail("the start guard comes after a movej (line " + std::to_string(s.line) +
                  "): it must come before the first motion");
        }
      }
      word.Expect('=', "after urplan_start");
      word.Expect('[', "to open the start guard's joint positions");
      guard_step = ScriptStep();
      guard_step.kind = ScriptStep::Kind::kStartGuard;
      guard_step.line = number;
      for (int i = 0; i < kArmJoints; ++i) {
        if (i > 0) word.Expect(',', "between the start guard's joint positions (it needs 6)");
        guard_step.q[i] = word.Number("the start guard's joint " + std::to_string(i + 1));
      }
      word.Expect(']', "after the start guard's 6 joint positions");
      if (!word.AtEnd()) word.Fail("unexpected text after the start guard's start" + word.Near());
      guard_first = std::string(trimmed);
      guard = Guard::kTolerance;
      seen_statement = true;
      continue;
    }
    if (trimmed.rfind("def ", 0) == 0) {
      if (state != State::kBefore || seen_statement) in.Fail("'def' inside a program");
      LineReader def(trimmed.substr(4), where);
      program.name = def.Identifier();
      if (!IsValidProgramName(program.name)) {
        in.Fail("program name '" + program.name +
                "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
      }
      def.Expect('(', "after the program name");
      def.Expect(')', "(programs take no arguments)");
      def.Expect(':', "after def NAME()");
      if (!def.AtEnd()) def.Fail("unexpected text after 'def " + program.name + "():'");
      state = State::kInside;
      continue;
    }
    {
      LineReader word(trimmed, where);
      if (word.Identifier() == "end" && word.AtEnd()) {
        if (state != State::kInside) in.Fail("'end' without 'def'");
        state = State::kAfter;
        continue;
      }
    }
    ScriptStep step = ParseStatement(in);
    step.line = number;
    program.steps.push_back(std::move(step));
    seen_statement = true;
  }
  if (guard == Guard::kTolerance || guard == Guard::kBody) {
    throw InputError(source + ":" + std::to_string(guard_step.line) +
                     ": the start guard is incomplete (the text ends inside it)");
  }
  if (state == State::kInside) {
    throw InputError(source + ": program '" + program.name + "' has no 'end'");
  }
  return program;
}

UrProgram LoadUrScript(const std::string& path) { return ParseUrScript(ReadFileBytes(path), path); }

ScriptMotion MotionOf(const UrProgram& program, const std::string& source) {
  ScriptMotion motion;
  double pending_hold = 0.0;  // sleep since the last target
  for (const ScriptStep& s : program.steps) {
    if (s.kind == ScriptStep::Kind::kMovel || s.kind == ScriptStep::Kind::kOutput ||
        s.kind == ScriptStep::Kind::kMarker || s.kind == ScriptStep::Kind::kPayloadSave ||
        s.kind == ScriptStep::Kind::kPayload || s.kind == ScriptStep::Kind::kPayloadRestore) {
      throw InputError(source + ":" + std::to_string(s.line) +
                       ": a task program (movel, outputs, step markers): verify it with "
                       "`urplan task verify`");
    }
    if (s.kind == ScriptStep::Kind::kStartGuard) {
      const std::string at = source + ":" + std::to_string(s.line) + ": ";
      if (motion.guard) throw InputError(at + "a second start guard (a program has one, first)");
      if (!motion.path.empty()) {
        throw InputError(at +
                         "the start guard comes after a movej: it must come before the "
                         "first motion");
      }
      motion.guard = StartGuard{s.q, s.tolerance};
      motion.guard_line = s.line;
      continue;
    }
    if (s.kind == ScriptStep::Kind::kSleep) {
      motion.sleep_s += s.seconds;
      pending_hold += s.seconds;
      if (!motion.blend.empty()) motion.blend.back() = 0.0;
    } else if (s.kind == ScriptStep::Kind::kMovej) {
      if (!motion.path.empty()) motion.moves.push_back(s.move);
      if (motion.path.empty()) motion.first_move = s.move;
      motion.path.push_back(s.q);
      motion.lines.push_back(s.line);
      motion.blend.push_back(s.move.r);
      motion.hold.push_back(0.0);
      if (motion.path.size() > 1) {
        motion.hold[motion.path.size() - 2] += pending_hold;
        pending_hold = 0.0;
      }
    }
  }
  if (motion.path.empty()) throw InputError(source + ": the program has no movej");
  if (motion.guard && motion.guard->start != motion.path.front()) {
    throw InputError(source + ":" + std::to_string(motion.guard_line) +
                     ": the start guard's start is not the first movej's target (line " +
                     std::to_string(motion.lines.front()) +
                     "): the guard must check the configuration the program starts from");
  }
  motion.blend.back() = 0.0;  // the program ends there
  motion.hold.back() += pending_hold;
  return motion;
}

}  // namespace urplan
