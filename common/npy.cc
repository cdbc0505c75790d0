#include "sagat/common/npy.h"

#include <zip.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include "sagat/common/error.h"
#include "sagat/common/internal/pickle.h"
#include "sagat/common/read_file.h"

namespace sagat {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicSize = 6;

std::string Field(const std::string& key, const std::string& part) {
  if (key.empty()) return part;
  return part.empty() ? key : key + "." + part;
}

uint32_t LittleEndian(const std::string& bytes, size_t at, size_t count) {
  uint32_t value = 0;
  for (size_t i = 0; i < count; ++i) {
    value |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  }
  return value;
}

// The header dict, a Python literal such as
//   {'descr': '<f8', 'fortran_order': False, 'shape': (3, 4, 4), }
// with string keys and values that are strings, True/False or tuples of integers.
class HeaderDictParser {
 public:
  HeaderDictParser(const std::string& text, const std::string& file, const std::string& key)
      : text_(text), file_(file), key_(key) {}

  NpyHeader Parse() {
    NpyHeader header;
    bool has_descr = false, has_order = false, has_shape = false;
    Expect('{');
    while (Peek() != '}') {
      const std::string name = String();
      Expect(':');
      if (name == "descr") {
        header.descr = String();
        has_descr = true;
      } else if (name == "fortran_order") {
        header.fortran_order = Boolean();
        has_order = true;
      } else if (name == "shape") {
        header.shape = Tuple();
        has_shape = true;
      } else {
        Fail("unknown key '" + name + "'");
      }
      if (Peek() == ',') ++at_;
    }
    if (!has_descr || !has_order || !has_shape) {
      Fail("needs 'descr', 'fortran_order' and 'shape'");
    }
    return header;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    ThrowInputError(file_, Field(key_, "header"), what + " in " + text_);
  }
  char Peek() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
    if (at_ >= text_.size()) Fail("unexpected end");
    return text_[at_];
  }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "' at character " + std::to_string(at_));
    ++at_;
  }
  std::string String() {
    const char quote = Peek();
    if (quote != '\'' && quote != '"')
      Fail("expected a string at character " + std::to_string(at_));
    const size_t end = text_.find(quote, at_ + 1);
    if (end == std::string::npos) Fail("unterminated string");
    std::string s = text_.substr(at_ + 1, end - at_ - 1);
    at_ = end + 1;
    return s;
  }
  bool Boolean() {
    Peek();
    for (const char* word : {"True", "False"}) {
      if (text_.compare(at_, std::strlen(word), word) == 0) {
        at_ += std::strlen(word);
        return word[0] == 'T';
      }
    }
    Fail("expected True or False at character " + std::to_string(at_));
  }
  std::vector<size_t> Tuple() {
    std::vector<size_t> values;
    Expect('(');
    while (Peek() != ')') {
      if (!std::isdigit(static_cast<unsigned char>(text_[at_])))
        Fail("expected a dimension at character " + std::to_string(at_));
      size_t value = 0;
      while (at_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[at_]))) {
        value = value * 10 + static_cast<size_t>(text_[at_++] - '0');
        if (value > (size_t{1} << 40)) Fail("dimension too large");
      }
      values.push_back(value);
      if (Peek() == ',') ++at_;
    }
    ++at_;
    return values;
  }

  const std::string& text_;
  const std::string& file_;
  const std::string& key_;
  size_t at_ = 0;
};

double ValueAt(const std::string& bytes, size_t at, bool is_double) {
  if (is_double) {
    double v;
    std::memcpy(&v, bytes.data() + at, sizeof v);
    return v;
  }
  float v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

// libzip's text for an error code.
std::string ZipErrorText(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

struct ZipCloser {
  void operator()(zip_t* archive) const { zip_discard(archive); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* file) const { zip_fclose(file); }
};

}  // namespace

std::string ShapeText(const std::vector<size_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::string NumpyArray::ShapeText() const { return sagat::ShapeText(shape); }

NpyHeader ParseNpyHeader(const std::string& bytes, const std::string& file,
                         const std::string& key) {
  if (bytes.size() < kMagicSize + 2 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    ThrowInputError(file, Field(key, ""), "not a .npy array (no \\x93NUMPY magic string)");
  }
  const int major = static_cast<unsigned char>(bytes[kMagicSize]);
  if (major < 1 || major > 3) {
    ThrowInputError(file, Field(key, "version"),
                    "unknown .npy format version " + std::to_string(major) + " (known: 1, 2, 3)");
  }
  // version 1 has a 2-byte header length, versions 2 and 3 a 4-byte one
  const size_t length_size = major == 1 ? 2 : 4;
  const size_t length_at = kMagicSize + 2;
  if (bytes.size() < length_at + length_size)
    ThrowInputError(file, Field(key, "header"), "truncated header");
  const size_t header_length = LittleEndian(bytes, length_at, length_size);
  const size_t header_at = length_at + length_size;
  if (bytes.size() < header_at + header_length) {
    ThrowInputError(file, Field(key, "header"),
                    "truncated header: " + std::to_string(header_length) + " bytes announced, " +
                        std::to_string(bytes.size() - header_at) + " present");
  }
  const std::string text = bytes.substr(header_at, header_length);
  NpyHeader header = HeaderDictParser(text, file, key).Parse();
  header.data_offset = header_at + header_length;
  return header;
}

namespace {

// Refuses a dtype other than little-endian float64 or float32.
void CheckFloatDescr(const std::string& descr, const std::string& file, const std::string& key) {
  if (descr == "<f8" || descr == "<f4") return;
  std::string why = "dtype '" + descr + "' is not read";
  if (descr == "|O") why += " (a pickled Python object, e.g. a dict or a list)";
  if (descr.size() > 1 && descr[0] == '>') why += " (big-endian)";
  ThrowInputError(file, Field(key, "descr"),
                  why +
                      "; sagat reads little-endian float64 '<f8' and float32 '<f4' (convert "
                      "with a.astype('<f8'))");
}

// The values of the array `header` describes, stored from byte `offset` of `bytes`.
NumpyArray DecodeArray(const std::string& bytes, size_t offset, const NpyHeader& header,
                       const std::string& file, const std::string& key) {
  CheckFloatDescr(header.descr, file, key);
  const bool is_double = header.descr == "<f8";
  NumpyArray array;
  array.descr = header.descr;
  array.shape = header.shape;
  size_t count = 1;
  for (size_t d : header.shape) count *= d;
  const size_t item = is_double ? 8 : 4;
  const size_t available = bytes.size() - offset;
  if (available < count * item) {
    ThrowInputError(file, Field(key, "data"),
                    "truncated: shape " + ShapeText(header.shape) + " of '" + header.descr +
                        "' needs " + std::to_string(count * item) + " bytes, the file has " +
                        std::to_string(available));
  }
  array.values.resize(count);
  if (!header.fortran_order || header.shape.size() < 2) {
    for (size_t i = 0; i < count; ++i) {
      array.values[i] = ValueAt(bytes, offset + i * item, is_double);
    }
    return array;
  }
  // column-major data: element i of the file has the first index varying fastest
  const size_t rank = header.shape.size();
  std::vector<size_t> c_stride(rank, 1);
  for (size_t d = rank - 1; d > 0; --d) c_stride[d - 1] = c_stride[d] * header.shape[d];
  std::vector<size_t> index(rank, 0);
  for (size_t i = 0; i < count; ++i) {
    size_t c_at = 0;
    for (size_t d = 0; d < rank; ++d) c_at += index[d] * c_stride[d];
    array.values[c_at] = ValueAt(bytes, offset + i * item, is_double);
    for (size_t d = 0; d < rank && ++index[d] == header.shape[d]; ++d) index[d] = 0;
  }
  return array;
}

// ---- the NumPy objects of a pickle (see internal/pickle.h: calls are records, never run)

using internal::PickleRef;
using Kind = internal::PickleValue::Kind;

// Reads what np.save pickles: ndarrays (numpy.core.multiarray._reconstruct with the state
// (version, shape, dtype, fortran_order, data)), dtypes (numpy.dtype(code, ...) with the state
// (version, byte order, ...)) and scalars (numpy.core.multiarray.scalar(dtype, bytes)).
class NumpyPickle {
 public:
  NumpyPickle(const std::string& file, const std::string& key) : file_(file), key_(key) {}

  [[noreturn]] void Fail(const std::string& part, const std::string& what) const {
    ThrowInputError(file_, Field(key_, part), what);
  }

  static bool IsCall(const PickleRef& v, const char* function) {
    if (v->kind != Kind::kCall) return false;
    const std::string& name = v->items[0]->text;
    // NumPy 1 pickles numpy.core, NumPy 2 numpy._core
    for (const char* module : {"numpy", "numpy.core.multiarray", "numpy._core.multiarray",
                               "numpy.core.numeric", "numpy._core.numeric"}) {
      if (name == std::string(module) + " " + function) return true;
    }
    return false;
  }

  // "<f8", "|O", ... of a pickled dtype.
  std::string Descr(const PickleRef& dtype, const std::string& part) const {
    const bool ok = IsCall(dtype, "dtype") && !dtype->items[1]->items.empty() &&
                    dtype->items[1]->items[0]->kind == Kind::kText && dtype->state &&
                    dtype->state->kind == Kind::kTuple && dtype->state->items.size() > 1 &&
                    dtype->state->items[1]->kind == Kind::kText;
    if (!ok) Fail(part, "expected a pickled numpy.dtype");
    const std::string code = dtype->items[1]->items[0]->text;
    if (!code.empty() && code[0] == 'O') return "|O";
    return dtype->state->items[1]->text + code;
  }

  // A pickled float ndarray.
  NumpyArray Array(const PickleRef& v, const std::string& part) const {
    // protocol 5: _frombuffer(data, dtype, shape, order)
    if (IsCall(v, "_frombuffer")) {
      const auto& args = v->items[1]->items;
      if (args.size() != 4 || args[0]->kind != Kind::kBytes || args[2]->kind != Kind::kTuple ||
          args[3]->kind != Kind::kText) {
        Fail(part, "expected numpy _frombuffer(data, dtype, shape, order)");
      }
      return Decode(args[0]->text, Descr(args[1], part), args[2], args[3]->text == "F", part);
    }
    const PickleRef& state = v->state;
    if (!IsCall(v, "_reconstruct") || !state || state->kind != Kind::kTuple ||
        state->items.size() != 5) {
      Fail(part, "expected a pickled numpy.ndarray");
    }
    const std::string descr = Descr(state->items[2], part);
    if (state->items[4]->kind != Kind::kBytes) {
      Fail(part, "dtype '" + descr + "' holds objects, not numbers");
    }
    return Decode(state->items[4]->text, descr, state->items[1], state->items[3]->integer != 0,
                  part);
  }

  // The numbers of `data`, of dtype `descr` and the pickled `shape` tuple.
  NumpyArray Decode(const std::string& data, const std::string& descr, const PickleRef& shape,
                    bool fortran_order, const std::string& part) const {
    NpyHeader header;
    header.descr = descr;
    header.fortran_order = fortran_order;
    if (shape->kind != Kind::kTuple) Fail(part, "a shape that is not a tuple");
    for (const PickleRef& d : shape->items) {
      if (d->kind != Kind::kInt || d->integer < 0) Fail(part, "a shape that is not whole numbers");
      header.shape.push_back(static_cast<size_t>(d->integer));
    }
    return DecodeArray(data, 0, header, file_, Field(key_, part));
  }

  // A dict key as text: an int, a string, or a NumPy scalar (np.float64(3.0) → "3").
  std::string KeyText(const PickleRef& k) const {
    if (k->kind == Kind::kInt) return std::to_string(k->integer);
    if (k->kind == Kind::kText) return k->text;
    double value = k->real;
    if (IsCall(k, "scalar") && k->items[1]->items.size() == 2 &&
        k->items[1]->items[1]->kind == Kind::kBytes) {
      const std::string descr = Descr(k->items[1]->items[0], "key");
      const std::string& raw = k->items[1]->items[1]->text;
      int64_t integer = 0;
      if (descr == "<f8" || descr == "<f4") {
        value = ValueAt(raw + std::string(8, '\0'), 0, descr == "<f8");
      } else if ((descr == "<i8" || descr == "<i4") && raw.size() >= (descr == "<i8" ? 8u : 4u)) {
        std::memcpy(&integer, raw.data(), descr == "<i8" ? 8 : 4);
        if (descr == "<i4") integer = static_cast<int32_t>(integer);
        return std::to_string(integer);
      } else {
        Fail("key", "a NumPy scalar of dtype '" + descr + "'");
      }
    } else if (k->kind != Kind::kFloat) {
      Fail("key", "a dict key that is not a number or a string");
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.15g", value);
    return text;
  }

 private:
  const std::string& file_;
  const std::string& key_;
};

}  // namespace

NumpyArray ParseNpy(const std::string& bytes, const std::string& file, const std::string& key) {
  const NpyHeader header = ParseNpyHeader(bytes, file, key);
  return DecodeArray(bytes, header.data_offset, header, file, key);
}

std::vector<NamedArray> ParseNpyDict(const std::string& bytes, const std::string& file,
                                     const std::string& key) {
  const NpyHeader header = ParseNpyHeader(bytes, file, key);
  if (header.descr != "|O" || !header.shape.empty()) {
    ThrowInputError(file, Field(key, "descr"),
                    "expected a pickled dict (a 0-d object array), got dtype '" + header.descr +
                        "' of shape " + ShapeText(header.shape));
  }
  const PickleRef top =
      internal::ReadPickle(bytes.substr(header.data_offset), file, Field(key, "pickle"));
  const NumpyPickle numpy(file, key);
  // a 0-d object array whose one item is the dict
  const PickleRef& state = top->state;
  const bool ok = NumpyPickle::IsCall(top, "_reconstruct") && state &&
                  state->kind == Kind::kTuple && state->items.size() == 5 &&
                  numpy.Descr(state->items[2], "pickle") == "|O" &&
                  state->items[4]->kind == Kind::kList && state->items[4]->items.size() == 1 &&
                  state->items[4]->items[0]->kind == Kind::kDict;
  if (!ok) numpy.Fail("pickle", "expected a NumPy object array holding one dict");
  const PickleRef& dict = state->items[4]->items[0];
  std::vector<NamedArray> arrays;
  for (size_t i = 0; i + 1 < dict->items.size(); i += 2) {
    NamedArray named;
    named.name = numpy.KeyText(dict->items[i]);
    named.array = numpy.Array(dict->items[i + 1], "[" + named.name + "]");
    arrays.push_back(std::move(named));
  }
  return arrays;
}

NumpyArray ReadNpy(const std::string& path) {
  return ParseNpy(ReadWholeFile(path, "NumPy array"), path, "");
}

NpzFile::NpzFile(const std::string& path) : path_(path) {
  int code = 0;
  std::unique_ptr<zip_t, ZipCloser> archive(zip_open(path.c_str(), ZIP_RDONLY, &code));
  if (!archive) {
    ThrowInputError(path, "", "not a readable .npz (zip) archive: " + ZipErrorText(code));
  }
  const zip_int64_t entries = zip_get_num_entries(archive.get(), 0);
  size_t total_bytes = 0;
  for (zip_int64_t i = 0; i < entries; ++i) {
    zip_stat_t stat;
    if (zip_stat_index(archive.get(), i, 0, &stat) != 0 || !(stat.valid & ZIP_STAT_NAME) ||
        !(stat.valid & ZIP_STAT_SIZE)) {
      ThrowInputError(path, "", "cannot read entry " + std::to_string(i) + " of the archive");
    }
    std::string name = stat.name;
    const std::string suffix = ".npy";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      name.resize(name.size() - suffix.size());
    }
    std::unique_ptr<zip_file_t, ZipFileCloser> member(zip_fopen_index(archive.get(), i, 0));
    if (!member) {
      ThrowInputError(path, name,
                      std::string("cannot open the member: ") + zip_strerror(archive.get()));
    }
    // the size is the archive's claim: bounded first, and the buffer grows with what the
    // member really holds
    if (stat.size > kMaxInputFileBytes - total_bytes) {
      ThrowInputError(path, name,
                      "the member claims " + std::to_string(stat.size) +
                          " bytes uncompressed; the archive's members may hold " +
                          std::to_string(kMaxInputFileBytes) + " bytes together at most");
    }
    total_bytes += static_cast<size_t>(stat.size);
    std::string bytes;
    constexpr size_t kChunkBytes = size_t{1} << 20;
    while (bytes.size() < stat.size) {
      const size_t read = bytes.size();
      const size_t want = std::min<size_t>(kChunkBytes, static_cast<size_t>(stat.size) - read);
      bytes.resize(read + want);
      const zip_int64_t got = zip_fread(member.get(), bytes.data() + read, want);
      if (got <= 0) {
        ThrowInputError(path, name,
                        "truncated or corrupt member: read " + std::to_string(read) + " of " +
                            std::to_string(stat.size) + " bytes (" +
                            zip_file_strerror(member.get()) + ")");
      }
      bytes.resize(read + static_cast<size_t>(got));
    }
    // the CRC is checked when the last byte has been read
    char extra;
    if (zip_fread(member.get(), &extra, 1) < 0) {
      ThrowInputError(path, name,
                      std::string("corrupt member: ") + zip_file_strerror(member.get()));
    }
    members_[name] = std::move(bytes);
  }
}

std::vector<std::string> NpzFile::keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, bytes] : members_) keys.push_back(key);
  return keys;
}

const std::string& NpzFile::Bytes(const std::string& key) const {
  const auto found = members_.find(key);
  if (found == members_.end()) {
    std::string list;
    for (const auto& [name, bytes] : members_) list += (list.empty() ? "" : ", ") + name;
    ThrowInputError(path_, key, "no such array in the archive (it has: " + list + ")");
  }
  return found->second;
}

NpyHeader NpzFile::Header(const std::string& key) const {
  return ParseNpyHeader(Bytes(key), path_, key);
}

NumpyArray NpzFile::Get(const std::string& key) const { return ParseNpy(Bytes(key), path_, key); }

std::vector<NamedArray> NpzFile::GetDict(const std::string& key) const {
  return ParseNpyDict(Bytes(key), path_, key);
}

}  // namespace sagat
