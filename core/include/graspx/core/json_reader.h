#pragma once
/// @file
/// The JSON field reader: typed access to the fields of a JSON document with
/// one error format for every file the project reads (object and hand
/// descriptions, scene files, quality inputs, manifests):
///
///     <source>: <field path>: <what is wrong>
///
/// e.g. `scene.json: objects[2].pose: expected 3 finite numbers, got ["x"]`.
/// `<source>` is the file as the user named it (or another label for a
/// document that came from memory); the field path is the JSON path from the
/// top level, members joined by '.', array elements as [i]; errors of the top
/// level itself read `<source>: top level: <what>`. Every error is a
/// core::InputError.
///
/// Usage:
///
///     const core::JsonDocument doc = core::JsonDocument::Load("scene.json");
///     const core::JsonField root = doc.root().Object();
///     const double h = root.Find("table") ? root.Get("table").NumberOr("height", 0.0) : 0.0;
///     for (std::size_t i = 0; i < root.Get("objects").Size(); ++i) {
///       const core::JsonField o = root.Get("objects").At(i);
///       const std::vector<double> pose = o.Get("pose").Numbers(3);
///     }
///
/// A JsonField is a view into its document: the document must outlive it.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace graspx::core {

class JsonField;

/// A parsed JSON document and the name its errors give it.
class JsonDocument {
 public:
  /// Reads and parses the file at `path`; errors name it as `path.string()`.
  /// @throws InputError "<path>: cannot open file" (missing, a directory or
  ///   unreadable) or "<path>: malformed JSON: <parser message>".
  static JsonDocument Load(const std::filesystem::path& path);
  /// Parses `text`; errors name it `source`.
  /// @throws InputError "<source>: malformed JSON: <parser message>".
  static JsonDocument Parse(std::string_view text, std::string source);
  /// Wraps a value that is already parsed (e.g. built by a caller).
  JsonDocument(nlohmann::json value, std::string source);

  /// The top-level value (empty field path).
  JsonField root() const;
  const std::string& source() const { return *source_; }
  const nlohmann::json& value() const { return *value_; }

 private:
  std::shared_ptr<const nlohmann::json> value_;
  std::shared_ptr<const std::string> source_;
};

/// One value of a document, with its field path. Every accessor checks the
/// value's type and range and throws InputError in the reader's format.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, const std::string& source, std::string path);

  const nlohmann::json& value() const { return *value_; }
  const std::string& source() const { return *source_; }
  /// The field path ("" for the top level).
  const std::string& path() const { return path_; }
  /// "<source>: <path>" (or "<source>" at the top level): the context a
  /// caller puts before an error it reports about this field's contents.
  std::string where() const;

  /// Throws InputError("<source>: <path>: <what>") ("<source>: top level:
  /// <what>" for the top level).
  [[noreturn]] void Fail(const std::string& what) const;

  // --- Structure -----------------------------------------------------------
  /// This field, checked to be an object / an array.
  const JsonField& Object() const;
  const JsonField& Array() const;
  bool IsObject() const { return value_->is_object(); }
  bool IsArray() const { return value_->is_array(); }
  /// True when this object has member `key` (false when it is no object).
  bool Has(std::string_view key) const;
  /// Member `key` of this object. @throws InputError "<path>.<key>: missing".
  JsonField Get(std::string_view key) const;
  /// Member `key` of this object, if present.
  std::optional<JsonField> Find(std::string_view key) const;
  /// Number of elements of this array.
  std::size_t Size() const;
  /// Element `i` of this array. @throws InputError when out of range.
  JsonField At(std::size_t i) const;
  /// The member names of this object, sorted (nlohmann::json keeps them so).
  std::vector<std::string> Keys() const;
  /// Field paths of the members of this object not in `known` (for warnings).
  std::vector<std::string> UnknownKeys(const std::vector<std::string_view>& known) const;

  // --- Scalars -------------------------------------------------------------
  /// A finite number.
  double Number() const;
  double PositiveNumber() const;     ///< > 0
  double NonNegativeNumber() const;  ///< >= 0
  /// A finite number in [lo, hi].
  double NumberIn(double lo, double hi) const;
  /// An integer (a number with no fractional part) in [lo, hi].
  long long Integer(long long lo, long long hi) const;
  bool Bool() const;
  std::string String() const;
  std::string NonEmptyString() const;

  /// An array of exactly `n` finite numbers ("expected n finite numbers, got
  /// ..." names the whole array).
  std::vector<double> Numbers(std::size_t n) const;
  /// An array of finite numbers of any length.
  std::vector<double> Numbers() const;

  // --- Optional members with a fallback -------------------------------------
  double NumberOr(std::string_view key, double fallback) const;
  bool BoolOr(std::string_view key, bool fallback) const;
  std::string StringOr(std::string_view key, const std::string& fallback) const;

 private:
  std::string Child(std::string_view key) const;
  const nlohmann::json* value_;
  const std::string* source_;
  std::string path_;
};

/// A short description of a JSON value for "got ..." in messages: the value
/// itself (strings quoted), cut after about 40 characters.
std::string DescribeJson(const nlohmann::json& value);

}  // namespace graspx::core
