#include "policy/text_tokenizer.h"

#include <algorithm>
#include <cctype>

#include "scenes/task.h"

namespace gos {

TextTokenizer::TextTokenizer(const std::vector<std::string>& phrasings) {
  std::vector<std::string> words;
  for (const std::string& phrasing : phrasings) {
    for (std::string& word : Words(phrasing)) words.push_back(std::move(word));
  }
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  words_ = {"<pad>", "<unk>"};
  words_.insert(words_.end(), words.begin(), words.end());
}

TextTokenizer TextTokenizer::FromAllTasks() { return TextTokenizer(AllLanguageGoals()); }

std::vector<std::string> TextTokenizer::Words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) {
      word += static_cast<char>(std::tolower(u));
    } else if (!word.empty()) {
      words.push_back(word);
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(word);
  return words;
}

std::vector<int> TextTokenizer::Encode(const std::string& text, int max_tokens) const {
  std::vector<int> ids;
  for (const std::string& word : Words(text)) {
    if (static_cast<int>(ids.size()) >= max_tokens) break;
    // words_[2..] are sorted: binary search.
    const auto found = std::lower_bound(words_.begin() + 2, words_.end(), word);
    ids.push_back(found != words_.end() && *found == word ? static_cast<int>(found - words_.begin())
                                                          : kUnknown);
  }
  if (ids.empty()) ids.push_back(kUnknown);
  return ids;
}

std::vector<std::string> AllLanguageGoals() {
  std::vector<std::string> goals;
  for (const auto& task : AllTasks()) {
    for (const std::string& goal : task->language_goals()) goals.push_back(goal);
  }
  return goals;
}

}  // namespace gos
