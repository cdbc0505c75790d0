#pragma once
/// @file
/// NumPy arrays on disk: `.npy` files (format versions 1, 2 and 3) and `.npz` archives of them
/// (a zip, stored by np.savez or deflated by np.savez_compressed), read as doubles.
///
/// Only little-endian float64 ('<f8') and float32 ('<f4') data are read; any other dtype —
/// big-endian, integers, a pickled Python object ('|O', what np.savez makes of a dict) — is
/// refused with an InputError naming the file, the array's key and the dtype. A pickled dict of
/// such arrays is read by ParseNpyDict.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace sagat {

/// The header of one .npy array.
struct NpyHeader {
  std::string descr;           ///< the dtype string, e.g. "<f8"
  bool fortran_order = false;  ///< column-major data
  std::vector<size_t> shape;   ///< () for a scalar
  size_t data_offset = 0;      ///< bytes from the start of the file to the data
};

/// A numeric array, its values in C (row-major) order whatever the file's order. Value type.
struct NumpyArray {
  std::string descr;  ///< the file's dtype ("<f8" or "<f4")
  std::vector<size_t> shape;
  std::vector<double> values;

  /// "(3, 4, 4)", as NumPy prints a shape.
  std::string ShapeText() const;
};

/// "(3, 4, 4)" for a shape, "(5,)" for one dimension, "()" for none.
std::string ShapeText(const std::vector<size_t>& shape);

/// Parses the header of .npy bytes. `file` and `key` name the array in errors (key "" for a
/// lone .npy file, else the npz member without ".npy").
/// @throws InputError naming file and key for a missing magic string, an unknown version, a
///   truncated header or a header dict without 'descr', 'fortran_order' and 'shape'.
NpyHeader ParseNpyHeader(const std::string& bytes, const std::string& file, const std::string& key);

/// Parses .npy bytes into doubles.
/// @throws InputError naming file, key and the field ("descr", "shape") and value for any
///   header fault, a dtype other than '<f8' or '<f4', or data shorter than the shape needs.
NumpyArray ParseNpy(const std::string& bytes, const std::string& file, const std::string& key);

/// An array with its name, e.g. a value of a pickled dict with its key.
struct NamedArray {
  std::string name;
  NumpyArray array;
};

/// Parses .npy bytes holding a pickled dict of float arrays — what np.save makes of
/// {key: array}, e.g. Contact-GraspNet's predictions per segment id — in the dict's order, the
/// keys as text (an int or a NumPy scalar 3.0 → "3"). A data-only pickle reader builds the
/// values (common/internal/pickle.h); no Python code runs.
/// @throws InputError naming file, key and the dict key for anything else: another dtype, a
///   pickle outside plain data and NumPy arrays, a value that is not a '<f8' or '<f4' array.
std::vector<NamedArray> ParseNpyDict(const std::string& bytes, const std::string& file,
                                     const std::string& key);

/// Reads a .npy file. @throws InputError as ParseNpy, or if the file cannot be read.
NumpyArray ReadNpy(const std::string& path);

/// The members of an .npz archive, read once. Value type; safe to share read-only.
class NpzFile {
 public:
  /// Reads every member's bytes. @throws InputError naming the file if it is not a readable
  ///   zip archive (missing, truncated, corrupt, a CRC error).
  explicit NpzFile(const std::string& path);

  const std::string& path() const { return path_; }
  /// The arrays' names (member names without ".npy"), sorted.
  std::vector<std::string> keys() const;
  bool Has(const std::string& key) const { return members_.count(key) > 0; }
  /// The header of array `key`. @throws InputError naming file and key if absent or malformed.
  NpyHeader Header(const std::string& key) const;
  /// Array `key`. @throws InputError as ParseNpy, or naming file and key (and the keys there
  ///   are) if absent.
  NumpyArray Get(const std::string& key) const;
  /// Array `key` holding a pickled dict of arrays. @throws InputError as ParseNpyDict.
  std::vector<NamedArray> GetDict(const std::string& key) const;

 private:
  const std::string& Bytes(const std::string& key) const;

  std::string path_;
  std::map<std::string, std::string> members_;  ///< by key: the .npy bytes
};

}  // namespace sagat
