#pragma once
// The running stage's progress as a checkpoint carries it: bytes that only the stage decodes, so
// that the runner and the checkpoint format never depend on what a stage counts. Layout: empty
// (the stage has not begun), or a layout byte and then
//   members_layout: the stage's progress record, member by member (`members`, as in
//                   SimulationState.cpp, so the bytes never depend on padding);
//   legacy_layout:  the three counters and the reals that checkpoint formats 2–5 kept for every
//                   stage, turned into the stage's record by its `from_legacy`.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/BinaryStream.h"

namespace dembreak {

class StageState {
 public:
  static constexpr std::uint8_t legacy_layout = 1;
  static constexpr std::uint8_t members_layout = 2;

  StageState() = default;
  /// Bytes read from `checkpoint`, which a refusal of them names.
  StageState(std::string bytes, std::string checkpoint)
      : bytes_(std::move(bytes)), checkpoint_(std::move(checkpoint)) {}
  /// A stage's progress in checkpoint formats 2–5; all zero is a stage that kept nothing.
  static StageState from_legacy(const std::array<std::uint64_t, 3>& stage_aux, const std::vector<double>& stage_values,
                                std::string checkpoint);

  bool empty() const { return bytes_.empty(); }
  const std::string& bytes() const { return bytes_; }

  /// The stage's record: default-constructed when the stage has not begun. Throws InputError
  /// naming the checkpoint when the bytes are not a T (e.g. of another length).
  template <class T>
  T load() const {
    if (bytes_.empty()) return T{};
    try {
      BinaryReader in(bytes_);
      const auto layout = in.get<std::uint8_t>();
      T progress{};
      if (layout == legacy_layout) {
        std::array<std::uint64_t, 3> stage_aux{};
        std::vector<double> stage_values;
        in.get(stage_aux);
        in.get_vector(stage_values);
        progress = T::from_legacy(stage_aux, stage_values);
      } else if (layout == members_layout) {
        Get get{in};
        progress.members(get);
      } else {
        throw BinaryFormatError("unknown layout");
      }
      if (in.remaining() != 0) throw BinaryFormatError("longer than the record");
      return progress;
    } catch (const BinaryFormatError& e) {
      refuse(T::label, e.what());
    }
  }

  template <class T>
  void store(const T& progress) {
    T record = progress;  // `members` lists the fields of a record it may also fill
    BinaryWriter out;
    out.put(members_layout);
    Put put{out};
    record.members(put);
    bytes_ = std::move(out.buffer);
  }

 private:
  struct Put {
    BinaryWriter& out;
    template <class F>
    void operator()(const F& field) {
      static_assert(std::is_arithmetic_v<F>, "progress fields are numbers or booleans");
      out.put(field);
    }
  };
  struct Get {
    BinaryReader& in;
    template <class F>
    void operator()(F& field) {
      static_assert(std::is_arithmetic_v<F>, "progress fields are numbers or booleans");
      in.get(field);
    }
  };
  [[noreturn]] void refuse(std::string_view record, std::string_view why) const;

  std::string bytes_;
  std::string checkpoint_;
};

}  // namespace dembreak
