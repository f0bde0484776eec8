// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// A reader and writer for C3D motion-capture files, outside the library (which has no I/O).
///
/// Follows "The C3D File Format User Guide" (Motion Lab Systems, c3d.org): the 512-byte header,
/// the parameter section (groups and parameters), and the 3D point / analog data section, for
/// the Intel, DEC (VAX F-float) and MIPS (big-endian IEEE) processor types and both integer
/// (POINT:SCALE > 0) and floating-point (POINT:SCALE < 0) storage. Files are always written as
/// Intel floating point. docs/reference/c3d.md lists every quirk handled and what the writer
/// changes.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gapless/core.hpp>

namespace gapless::c3d {

/// Thrown by `read` for input that is not a readable C3D file (truncated, corrupt, inconsistent).
/// The message names the file and the byte offset where the problem was found; both are also
/// available separately.
class format_error : public std::runtime_error {
public:
  format_error(std::string_view file, std::uint64_t offset, std::string_view what);
  const std::string& file() const noexcept { return file_; }
  std::uint64_t offset() const noexcept { return offset_; }

private:
  std::string file_;
  std::uint64_t offset_ = 0;
};

/// Byte order and float format of a file (the fourth byte of the parameter section).
enum class processor_type : std::uint8_t {
  intel = 84, ///< little-endian, IEEE floats
  dec = 85,   ///< little-endian integers, VAX F-floats (16-bit words swapped, exponent bias 129)
  mips = 86   ///< big-endian, IEEE floats (SGI/MIPS, also used by some Motorola systems)
};

std::string_view to_string(processor_type p) noexcept;

/// The type byte of a parameter; the magnitude is the size of one element in bytes.
enum class parameter_type : std::int8_t { character = -1, byte = 1, integer = 2, real = 4 };

/// A parameter group. `id` is positive (the file stores groups with the negated id).
struct group {
  int id = 0;
  std::string name;
  std::string description;
  bool locked = false;

  friend bool operator==(const group&, const group&) = default;
};

/// One parameter, exactly as the file holds it, with its data decoded to Intel byte order
/// (little-endian integers, IEEE floats) whatever the file's processor type.
struct parameter {
  std::string group; ///< name of the group with id `group_id` ("" when the file has none)
  int group_id = 0;  ///< positive
  std::string name;
  std::string description;
  parameter_type type = parameter_type::integer;
  std::vector<int> dimensions; ///< empty for a scalar; for characters the first is the string length
  std::vector<std::uint8_t> data; ///< element_count() * element_size() bytes, Intel order
  bool locked = false;

  /// Bytes per element: 1 for characters and bytes, 2 for integers, 4 for reals.
  std::size_t element_size() const noexcept;
  /// Product of the dimensions (1 for a scalar).
  std::size_t element_count() const noexcept;

  /// Character data as strings: one per column of the first dimension (LABELS: one per point),
  /// trailing blanks and NULs removed. Non-character data gives an empty vector. A string
  /// length of 0 (dimensions {0, n, ...}) gives n·... empty strings, at most 65 535.
  std::vector<std::string> as_strings() const;
  /// All character data as one string, trailing blanks and NULs removed.
  std::string as_string() const;
  /// Integers as signed values (int16 sign-extended, bytes 0..255, reals rounded toward zero
  /// and clamped to the int32 range). Characters give their byte values.
  std::vector<std::int32_t> as_integers() const;
  /// Integers read as unsigned 16-bit words (C3D stores counts such as DATA_START, FRAMES this
  /// way); bytes 0..255; reals rounded toward zero, negative ones as 0.
  std::vector<std::uint32_t> as_unsigned() const;
  /// Values as floats (integers converted).
  std::vector<float> as_floats() const;

  /// Parameters built from values (for writers and tests).
  static parameter from_integers(std::string group, std::string name, std::vector<std::int16_t> values,
                                 std::vector<int> dimensions);
  static parameter from_floats(std::string group, std::string name, std::vector<float> values,
                               std::vector<int> dimensions);
  /// Strings padded with blanks to a common length: dimensions {length, count}.
  static parameter from_strings(std::string group, std::string name, const std::vector<std::string>& values);

  friend bool operator==(const parameter&, const parameter&) = default;
};

/// An event of the header's event table (up to 18).
struct event {
  std::string label; ///< up to 4 characters, trailing blanks removed
  float time_seconds = 0;
  bool displayed = true;

  friend bool operator==(const event&, const event&) = default;
};

/// Per marker-frame camera masks (7 bits, bit i = camera i + 1 saw the marker).
using camera_mask_matrix = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;

/// Everything a C3D file holds, decoded.
///
/// `points` is the part the library works on: millimetres whatever the file's unit, gaps as
/// NaN, marker names unique (see `labels` for the names as stored). The other members keep
/// what is needed to write the file back without loss.
struct recording {
  /// Point trajectories; rate from POINT:RATE, first frame from the header (or TRIAL). Each
  /// point's role comes from POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS and REACTIONS (the
  /// points they name are model outputs, in their own unit, see `unit_of`; every other point
  /// is a marker, in mm whatever the file's unit). The writer writes the roles back.
  /// A marker-frame is a gap when its residual word is negative, when x = y = z = 0 exactly,
  /// or when a coordinate is NaN or infinite.
  gapless::clip<double> points;
  /// POINT:LABELS (+ LABELS2, LABELS3, ...) as stored, trimmed, one per point (may repeat or
  /// be empty; the clip's names are these made unique).
  std::vector<std::string> labels;
  /// POINT:DESCRIPTIONS (+ DESCRIPTIONS2, ...), one per point ("" where absent).
  std::vector<std::string> descriptions;
  /// frames × points: the residual in the file's length unit (residual byte × |POINT:SCALE|);
  /// -1 at every gap. A residual of 0 marks a processed (interpolated, filtered) sample.
  Eigen::MatrixXf residuals;
  /// frames × points: the camera masks (0 at gaps).
  camera_mask_matrix camera_masks;
  /// (frames · analog_per_frame) × channels: the analog samples as stored, without
  /// ANALOG:OFFSET / SCALE / GEN_SCALE applied (integers converted to float exactly, unsigned
  /// ones when ANALOG:FORMAT is "UNSIGNED"). `analog_in_units` applies the scaling.
  Eigen::MatrixXf analog;
  /// Analog samples per channel per point frame (analog rate / point rate).
  int analog_per_frame = 1;
  /// The length unit of the file (POINT:UNITS); `points` is in mm regardless.
  length_unit units = length_unit::millimetre;
  /// Processor type of the file read (the writer always writes Intel).
  processor_type processor = processor_type::intel;
  /// POINT:SCALE as read: negative for float storage, positive for integer storage.
  float point_scale = -1.0f;
  /// Header word 6, kept as read.
  int max_interpolation_gap = 0;
  /// The header's event table.
  std::vector<event> events;
  /// Every group and parameter of the file, in file order.
  std::vector<group> groups;
  std::vector<parameter> parameters;
  /// What the reader repaired or chose (duplicate labels renamed, disagreeing pointers, ...).
  std::vector<std::string> warnings;

  bool float_storage() const noexcept { return point_scale < 0; }
  double analog_rate() const noexcept { return points.rate() * analog_per_frame; }
  /// The first parameter GROUP:NAME, or nullptr.
  const parameter* find_parameter(std::string_view group_name, std::string_view name) const noexcept;
  parameter* find_parameter(std::string_view group_name, std::string_view name) noexcept;
};

/// Reads a C3D file. Throws `format_error` for malformed content and
/// `std::filesystem::filesystem_error` when the file cannot be opened or read. The same checks
/// and results as `read(span)`, but the data section is read from the file in chunks of about
/// 4 MiB, so the file's bytes are never all in memory beside the decoded recording.
recording read(const std::filesystem::path& path);

/// Reads C3D content from memory; `name_for_messages` names it in errors and warnings.
/// Never reads outside `bytes`; every count (parameter elements, frames × points, labels) is
/// checked against the bytes that remain before anything is allocated, and a frame without
/// points or analog counts as one byte. O(file size · log).
recording read(std::span<const std::byte> bytes, std::string_view name_for_messages);

/// Encodes `rec` as an Intel floating-point C3D file (see docs/reference/c3d.md for what is
/// updated). Throws `gapless::invalid_argument` when the members disagree in shape or a count
/// does not fit the format.
std::vector<std::byte> write(const recording& rec);

/// Writes `rec` to `path` (overwriting it): the bytes `write(rec)` gives, the data encoded and
/// written in chunks of about 4 MiB, so a large recording is never in memory twice. Throws as
/// `write(rec)` before the file is opened (a recording the format cannot hold leaves the file as
/// it was), and `std::filesystem::filesystem_error` when the file cannot be written.
void write(const recording& rec, const std::filesystem::path& path);

/// The unit of the points of `role` in `rec.points`: "mm" for markers and virtual markers
/// (converted on reading), else the file's POINT:ANGLE_UNITS, FORCE_UNITS, MOMENT_UNITS,
/// POWER_UNITS or SCALAR_UNITS ("" when the file does not say).
std::string unit_of(const recording& rec, point_role role);

/// Sets GROUP:NAME of `rec` to `value` (its group and name): in place when the recording has
/// it (keeping its description, lock and position), else appended, with the group created
/// when the file has none of that name.
void set_parameter(recording& rec, parameter value);
/// Removes every parameter GROUP:NAME of `rec` (nothing when there is none).
void erase_parameter(recording& rec, std::string_view group_name, std::string_view name);

/// An event of the EVENT group, as Vicon Nexus and Mokka write them (EVENT:USED, CONTEXTS,
/// LABELS, DESCRIPTIONS, SUBJECTS, TIMES, ICON_IDS, GENERIC_FLAGS), which has no limit of 18
/// and no limit of 4 characters as the header's table has.
struct trial_event {
  std::string context;     ///< "Left", "Right", "General", ... (EVENT:CONTEXTS)
  std::string label;       ///< "Foot Strike", a sign's name, ... (EVENT:LABELS)
  std::string description; ///< EVENT:DESCRIPTIONS ("" when absent)
  std::string subject;     ///< EVENT:SUBJECTS ("" when absent)
  /// EVENT:TIMES, minutes · 60 + seconds, from the start of the trial where frame 1 is 0 s
  /// (c3d.org, "EVENT:TIMES"): frame number `frame_of_event` in the file's numbering.
  double seconds = 0;

  friend bool operator==(const trial_event&, const trial_event&) = default;
};

/// The EVENT group's events of `rec` in file order (none when the file has no EVENT:USED).
/// Throws `gapless::invalid_argument`, naming the parameter, when TIMES,
/// LABELS or CONTEXTS hold fewer entries than EVENT:USED says.
std::vector<trial_event> events_of(const recording& rec);
/// Replaces the EVENT group's events of `rec` by `events` (EVENT:USED and every list above,
/// TIMES as [whole minutes, seconds]); the header's table (`recording::events`) is left alone.
/// Throws `gapless::invalid_argument` for more than 65 535 events, a time that is not finite
/// or before frame 1, or a text longer than 255 characters.
void set_events(recording& rec, const std::vector<trial_event>& events);
/// The frame number (the file's numbering, frame 1 at 0 s) of an event at `seconds`, to the
/// nearest frame at `rate_hz`; and the time of frame number `frame`.
long frame_of_event(double seconds, double rate_hz);
double seconds_of_frame(long frame, double rate_hz);

/// `rec` with only the points `keep` (indices into `rec.points`, in the order given, each at most
/// once): their trajectories, roles, names, labels, descriptions, residuals and camera masks.
/// Analog data, events and every parameter are kept (the writer rewrites POINT:LABELS, USED and
/// the model-output lists from the points). Throws `gapless::invalid_argument` for an index
/// out of range or given twice.
recording select_points(const recording& rec, const std::vector<Eigen::Index>& keep);

/// An event of either kind at its frame number (the file's numbering).
struct framed_event {
  long frame = 0;
  trial_event event;        ///< a header event: its label, context "", seconds from the first frame stored
  bool from_header = false; ///< from the header's event table, not the EVENT group
};

/// Every event of `rec` at its frame: the EVENT group's (frame round(t · rate) + 1) and the
/// header table's (frame first_frame + round(t · rate): its times count from the first frame
/// stored), in the order of their frames (the EVENT group's first among equals).
std::vector<framed_event> events_with_frames(const recording& rec);

/// What `cut` kept and dropped, for the command that cut to say.
struct cut_report {
  long first_frame = 0, last_frame = 0; ///< the frames kept (the file's numbering)
  long frames_before = 0;               ///< the recording's frames before the cut
  std::size_t events_kept = 0, events_dropped = 0;               ///< EVENT group
  std::size_t header_events_kept = 0, header_events_dropped = 0; ///< the header's table
};

/// `rec` cut to its rows [begin, end): points, residuals, camera masks and analog samples of
/// those frames, the frame numbers kept (the first frame becomes the number of row `begin`), the
/// EVENT group's events inside the kept frames (their times stay: frame 1 is still 0 s), the
/// header's events inside them moved by the frames cut before (their times count from the
/// first frame stored, c3d.org "Event times"). Every other parameter is kept as it was.
/// Throws `gapless::invalid_argument` unless 0 ≤ begin < end ≤ frames.
recording cut(const recording& rec, Eigen::Index begin, Eigen::Index end, cut_report* report = nullptr);

/// The analog samples in physical units: (stored − ANALOG:OFFSET[c]) · ANALOG:SCALE[c] ·
/// ANALOG:GEN_SCALE (missing parameters count as offset 0, scale 1).
Eigen::MatrixXd analog_in_units(const recording& rec);

} // namespace gapless::c3d
