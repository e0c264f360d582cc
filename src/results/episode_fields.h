// One definition of an episode's fields. The column tables below drive everything that lists
// them: the schema of the results store, its SELECT and INSERT lists, reading a row,
// deterministicDifference, and the JSON form (the worker-to-parent lines of `vigo bench` and
// the output of `vigo episode`). Adding a field is one row here (beside its member in
// episode_result.h), with `since` the new schema version (kSchemaVersion in result_store.cpp).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <variant>

#include "results/episode_result.h"

namespace vigo {

// A field's value as stored: integers (also flags and enum codes), the seed, reals, text.
using FieldValue = std::variant<std::int64_t, std::uint64_t, double, std::string>;

enum class FieldKind {
  Text,      // TEXT NOT NULL; JSON string
  Integer,   // INTEGER; JSON number
  Real,      // REAL, NaN stored as NULL; JSON number, NaN as null
  Seed,      // unsigned 64-bit, stored as decimal TEXT (SQLite integers are signed); JSON number
  Outcome,   // INTEGER code (Outcome); JSON name (outcomeName)
  EndEvent,  // INTEGER code (EndEvent); JSON name (endEventName)
  Index,     // INTEGER, -1 (none) stored as NULL; JSON number
  Flag,      // INTEGER 0 / 1 NOT NULL; JSON bool
};

template <typename Record>
struct Column {
  const char* name;  // SQL column, JSON key, and the field's name in differences
  FieldKind kind;
  int since;  // the schema version that added it: older files read the default
  FieldValue (*get)(const Record&);
  void (*set)(Record&, const FieldValue&);
};

// The episodes table, in order (the method is stored as a reference to the methods table).
std::span<const Column<EpisodeResult>> episodeColumns();
// The failure facts, stored in the episodes table after episodeColumns(); all NULL when not
// recorded (EpisodeFacts::recorded false).
std::span<const Column<EpisodeFacts>> factColumns();
// The episode_movers table: one row per moving obstacle (EpisodeFacts::movers).
std::span<const Column<MoverFacts>> moverColumns();
// The timings table (not deterministic: never compared).
std::span<const Column<EpisodeTimings>> timingColumns();

// The first deterministic field (everything but the timings) in which two results differ, as
// "reason ('a' vs 'b')", or an empty string when they are the same episode result. NaN
// equals NaN here.
std::string deterministicDifference(const EpisodeResult& a, const EpisodeResult& b);

// Lossless JSON: the episode columns, "facts" (null when not recorded, else the fact columns
// and "movers") and "timings". from_json throws nlohmann::json::exception on a malformed
// object, std::invalid_argument on an unknown outcome or end event.
void to_json(nlohmann::ordered_json& j, const EpisodeResult& r);
void from_json(const nlohmann::json& j, EpisodeResult& r);
nlohmann::ordered_json factsToJson(const EpisodeFacts& facts);
EpisodeFacts factsFromJson(const nlohmann::json& j);

// A value in the text of a difference: quoted text, integers, reals with 17 digits, names.
std::string fieldText(FieldKind kind, const FieldValue& v);
// Exact equality, NaN equal to NaN (stored reals round-trip exactly).
bool sameField(FieldKind kind, const FieldValue& a, const FieldValue& b);

}  // namespace vigo
