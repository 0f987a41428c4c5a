// The word-level tokenizer of the learned text encoder (DESIGN.md, "The network", item 6: no
// pretrained CLIP offline). The vocabulary is built deterministically from phrasings -- by
// default every task's language goals (AllTasks(), TaskSpec::language_goals()) -- lower-cased
// and split at anything that is not a letter or a digit, sorted. Unknown words map to <unk>.
#pragma once

#include <string>
#include <vector>

namespace gos {

class TextTokenizer {
 public:
  static constexpr int kPad = 0;
  static constexpr int kUnknown = 1;

  // Vocabulary from `phrasings` (sorted unique words after <pad>, <unk>).
  explicit TextTokenizer(const std::vector<std::string>& phrasings);
  // Vocabulary from every task's language goals.
  static TextTokenizer FromAllTasks();

  // Lower-cased words of `text` ("Open the oven!" -> open, the, oven).
  static std::vector<std::string> Words(const std::string& text);

  // Word ids of `text`, cut at `max_tokens`; at least one id (<unk> for an empty text).
  std::vector<int> Encode(const std::string& text, int max_tokens) const;

  int vocabulary_size() const { return static_cast<int>(words_.size()); }
  const std::vector<std::string>& words() const { return words_; }  // id -> word

 private:
  std::vector<std::string> words_;
};

// Every task's language goals, in AllTasks() order.
std::vector<std::string> AllLanguageGoals();

}  // namespace gos
