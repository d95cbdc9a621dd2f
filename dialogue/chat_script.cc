#include "dialogue/chat_script.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "model/text.h"

namespace selfassess {
namespace {

// A line quoted in a message, cut when long.
std::string Quote(std::string_view text) {
  constexpr std::size_t kMax = 60;
  if (text.size() <= kMax) return std::string(text);
  return std::string(text.substr(0, kMax)) + "...";
}

// The seconds of "@wait SECONDS", or the message for a bad argument.
Result<double> ParseSeconds(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    return MakeError(ErrorCode::kParse,
                     fmt::format("@wait expects seconds or 'done', got '{}'", Quote(text)));
  }
  if (!std::isfinite(value) || value < 0.0) {
    return MakeError(ErrorCode::kParse,
                     fmt::format("@wait expects a finite number of seconds >= 0, got '{}'",
                                 Quote(text)));
  }
  return value;
}

}  // namespace

Result<ChatScript> ParseChatScript(std::string_view text, std::string_view source_name) {
  ChatScript script;
  script.source_name = std::string(source_name);
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t newline = text.find('\n', pos);
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
    std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++number;
    auto fail = [&](const std::string& what) {
      return MakeError(ErrorCode::kParse, fmt::format("{}:{}: {}", source_name, number, what));
    };
    std::string_view line = Trim(raw);
    if (line.empty() || line.front() == '#') continue;
    ChatLine item;
    item.line = number;
    if (line.substr(0, 6) == "Human:" || line.substr(0, 6) == "human:") {
      item.kind = ChatLine::Kind::kHuman;
      item.text = std::string(Trim(line.substr(6)));
      if (item.text.empty()) return fail("expected an utterance after 'Human:'");
    } else if (line.front() == '@') {
      std::size_t space = line.find_first_of(" \t");
      std::string_view directive = line.substr(0, space);
      std::string_view argument =
          space == std::string_view::npos ? std::string_view() : Trim(line.substr(space));
      if (directive == "@after") {
        if (argument.empty()) return fail("@after expects a step such as look(left)");
        auto step = Term::Parse(argument);
        if (!step) {
          return fail(fmt::format("@after expects a step such as look(left): {}",
                                  step.error().message));
        }
        if (!step->is_atomic_or_compound()) {
          return fail(fmt::format("@after expects a step such as look(left), got '{}'",
                                  Quote(argument)));
        }
        item.kind = ChatLine::Kind::kAfter;
        item.step = std::move(*step);
      } else if (directive == "@wait") {
        if (argument == "done") {
          item.kind = ChatLine::Kind::kWaitDone;
        } else if (auto seconds = ParseSeconds(argument)) {
          item.kind = ChatLine::Kind::kWait;
          item.seconds = *seconds;
        } else {
          return fail(seconds.error().message);
        }
      } else {
        return fail(fmt::format("unknown directive '{}'", Quote(directive)));
      }
    } else {
      return fail(fmt::format(
          "expected 'Human: ...', '# comment', '@after STEP' or '@wait SECONDS|done', got '{}'",
          Quote(line)));
    }
    script.lines.push_back(std::move(item));
  }
  return script;
}

Result<void> CheckScriptSteps(const ChatScript& script, const ActionLibrary& library) {
  for (const ChatLine& line : script.lines) {
    if (line.kind != ChatLine::Kind::kAfter || library.Find(line.step)) continue;
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("{}:{}: @after {}: no action of the library is {}",
                                 script.source_name, line.line, line.step.ToString(),
                                 line.step.ToString()));
  }
  return Ok();
}

Result<ChatScript> LoadChatScript(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: is a directory, not a chat script", path));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    return MakeError(ErrorCode::kIo, fmt::format("{}: cannot open chat script", path));
  }
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) {
    return MakeError(ErrorCode::kIo, fmt::format("{}: cannot read chat script", path));
  }
  return ParseChatScript(content.str(), path);
}

ScriptPlayer::ScriptPlayer(Conversation& conversation, GoalManager& manager,
                           VirtualClock* clock, std::function<void()> after_line)
    : conversation_(conversation),
      manager_(manager),
      clock_(clock),
      after_line_(std::move(after_line)) {}

Result<std::vector<std::string>> ScriptPlayer::Play(const ChatScript& script) {
  std::vector<std::string> transcript;
  for (const ChatLine& line : script.lines) {
    switch (line.kind) {
      case ChatLine::Kind::kHuman:
        transcript.push_back("Human: " + line.text);
        transcript.push_back("Robot: " + conversation_.Respond(line.text));
        break;
      case ChatLine::Kind::kAfter:
        if (auto done = manager_.RunUntilFinished(line.step); !done) {
          // The script asked for what cannot happen: bad input (exit 2), whatever the
          // manager's reason (no goal running is its kFailedPrecondition).
          Error error = done.error().WithContext(
              fmt::format("{}:{}: @after {}", script.source_name, line.line,
                          line.step.ToString()));
          if (error.code == ErrorCode::kFailedPrecondition) {
            error.code = ErrorCode::kInvalidArgument;
          }
          return std::unexpected(std::move(error));
        }
        break;
      case ChatLine::Kind::kWait:
        manager_.RunFor(line.seconds, clock_);
        break;
      case ChatLine::Kind::kWaitDone:
        manager_.RunUntilIdle();
        break;
    }
    if (after_line_) after_line_();
  }
  return transcript;
}

}  // namespace selfassess
