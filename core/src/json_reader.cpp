#include "graspx/core/json_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "graspx/core/input_error.h"

namespace graspx::core {

using nlohmann::json;

std::string DescribeJson(const json& value) {
  constexpr std::size_t kMax = 40;
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

JsonDocument JsonDocument::Load(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(source + ": cannot open file (it is a directory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(source + ": cannot read file");
  return Parse(text.str(), source);
}

JsonDocument JsonDocument::Parse(std::string_view text, std::string source) {
  json value;
  try {
    value = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {  // syntax error, number overflow
    throw InputError(source + ": malformed JSON: " + e.what());
  }
  return JsonDocument(std::move(value), std::move(source));
}

JsonDocument::JsonDocument(json value, std::string source)
    : value_(std::make_shared<const json>(std::move(value))),
      source_(std::make_shared<const std::string>(std::move(source))) {}

JsonField JsonDocument::root() const { return JsonField(*value_, *source_, ""); }

JsonField::JsonField(const json& value, const std::string& source, std::string path)
    : value_(&value), source_(&source), path_(std::move(path)) {}

std::string JsonField::where() const { return path_.empty() ? *source_ : *source_ + ": " + path_; }

void JsonField::Fail(const std::string& what) const {
  throw InputError((path_.empty() ? *source_ + ": top level" : where()) + ": " + what);
}

std::string JsonField::Child(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const JsonField& JsonField::Object() const {
  if (!value_->is_object()) Fail("expected an object, got " + DescribeJson(*value_));
  return *this;
}

const JsonField& JsonField::Array() const {
  if (!value_->is_array()) Fail("expected an array, got " + DescribeJson(*value_));
  return *this;
}

bool JsonField::Has(std::string_view key) const {
  return value_->is_object() && value_->find(key) != value_->end();
}

JsonField JsonField::Get(std::string_view key) const {
  Object();
  const auto it = value_->find(key);
  if (it == value_->end()) throw InputError(*source_ + ": " + Child(key) + ": missing");
  return JsonField(*it, *source_, Child(key));
}

std::optional<JsonField> JsonField::Find(std::string_view key) const {
  Object();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonField(*it, *source_, Child(key));
}

std::size_t JsonField::Size() const {
  Array();
  return value_->size();
}

JsonField JsonField::At(std::size_t i) const {
  if (i >= Size()) {
    Fail("has " + std::to_string(value_->size()) + " elements, element " + std::to_string(i) +
         " was asked for");
  }
  return JsonField((*value_)[i], *source_, path_ + "[" + std::to_string(i) + "]");
}

std::vector<std::string> JsonField::Keys() const {
  Object();
  std::vector<std::string> keys;
  for (const auto& item : value_->items()) keys.push_back(item.key());
  return keys;
}

std::vector<std::string> JsonField::UnknownKeys(const std::vector<std::string_view>& known) const {
  std::vector<std::string> unknown;
  for (const std::string& key : Keys()) {
    bool found = false;
    for (std::string_view k : known) found = found || k == key;
    if (!found) unknown.push_back(Child(key));
  }
  return unknown;
}

double JsonField::Number() const {
  if (!value_->is_number()) Fail("expected a number, got " + DescribeJson(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number, got " + DescribeJson(*value_));
  return v;
}

double JsonField::PositiveNumber() const {
  const double v = Number();
  if (!(v > 0)) Fail("must be > 0, got " + DescribeJson(*value_));
  return v;
}

double JsonField::NonNegativeNumber() const {
  const double v = Number();
  if (!(v >= 0)) Fail("must be >= 0, got " + DescribeJson(*value_));
  return v;
}

double JsonField::NumberIn(double lo, double hi) const {
  const double v = Number();
  if (!(v >= lo && v <= hi)) {
    std::ostringstream range;
    range << "must be in [" << lo << ", " << hi << "], got " << DescribeJson(*value_);
    Fail(range.str());
  }
  return v;
}

long long JsonField::Integer(long long lo, long long hi) const {
  const double v = Number();
  if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    Fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         DescribeJson(*value_));
  }
  return static_cast<long long>(v);
}

bool JsonField::Bool() const {
  if (!value_->is_boolean()) Fail("expected true or false, got " + DescribeJson(*value_));
  return value_->get<bool>();
}

std::string JsonField::String() const {
  if (!value_->is_string()) Fail("expected a string, got " + DescribeJson(*value_));
  return value_->get<std::string>();
}

std::string JsonField::NonEmptyString() const {
  std::string s = String();
  if (s.empty()) Fail("expected a non-empty string");
  return s;
}

std::vector<double> JsonField::Numbers(std::size_t n) const {
  const auto finite = [](const json& v) { return v.is_number() && std::isfinite(v.get<double>()); };
  bool ok = value_->is_array() && value_->size() == n;
  for (std::size_t i = 0; ok && i < n; ++i) ok = finite((*value_)[i]);
  if (!ok) {
    Fail("expected " + std::to_string(n) + " finite number" + (n == 1 ? "" : "s") + ", got " +
         DescribeJson(*value_));
  }
  std::vector<double> out;
  for (const json& v : *value_) out.push_back(v.get<double>());
  return out;
}

std::vector<double> JsonField::Numbers() const {
  if (!value_->is_array()) Fail("expected an array of numbers, got " + DescribeJson(*value_));
  std::vector<double> out;
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(At(i).Number());
  return out;
}

double JsonField::NumberOr(std::string_view key, double fallback) const {
  const auto f = Find(key);
  return f ? f->Number() : fallback;
}

bool JsonField::BoolOr(std::string_view key, bool fallback) const {
  const auto f = Find(key);
  return f ? f->Bool() : fallback;
}

std::string JsonField::StringOr(std::string_view key, const std::string& fallback) const {
  const auto f = Find(key);
  return f ? f->String() : fallback;
}

}  // namespace graspx::core
