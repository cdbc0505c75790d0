// NumPy .npy and .npz files, written by NumPy itself at test time.
#include "sagat/common/npy.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sagat/common/error.h"
#include "sagat/common/read_file.h"
#include "tests/test_util.h"

namespace sagat {
namespace {

using test::ErrorOf;

const std::string kTmp = ::testing::TempDir();

// Runs a NumPy script with `tmp` the temporary folder; fails the test if it fails.
void Numpy(const std::string& name, const std::string& body) {
  const test::CommandResult r =
      test::RunPython(name, "import numpy as np\ntmp = '" + kTmp + "'\n" + body);
  ASSERT_EQ(r.code, 0) << r.output;
}

TEST(Npy, ReadsFloat64AndFloat32InCOrder) {
  Numpy("f8_f4",
        "a = np.arange(24, dtype='<f8').reshape(2, 3, 4) / 8\n"
        "np.save(tmp + 'f8.npy', a)\n"
        "np.save(tmp + 'f4.npy', a.astype('<f4'))\n");
  for (const char* name : {"f8.npy", "f4.npy"}) {
    const NumpyArray a = ReadNpy(kTmp + name);
    ASSERT_EQ(a.shape, (std::vector<size_t>{2, 3, 4})) << name;
    EXPECT_EQ(a.ShapeText(), "(2, 3, 4)");
    ASSERT_EQ(a.values.size(), 24u);
    for (size_t i = 0; i < 24; ++i) EXPECT_EQ(a.values[i], i / 8.0) << name << " " << i;
  }
  EXPECT_EQ(ReadNpy(kTmp + "f4.npy").descr, "<f4");
}

TEST(Npy, FortranOrderAndVersion2HeadersReadTheSameValues) {
  Numpy("fortran_v2",
        "import numpy.lib.format as f\n"
        "a = np.arange(12.0).reshape(3, 4)\n"
        "np.save(tmp + 'fortran.npy', np.asfortranarray(a))\n"
        "with open(tmp + 'v2.npy', 'wb') as out: f.write_array(out, a, version=(2, 0))\n"
        "with open(tmp + 'v3.npy', 'wb') as out: f.write_array(out, a, version=(3, 0))\n");
  for (const char* name : {"fortran.npy", "v2.npy", "v3.npy"}) {
    const NumpyArray a = ReadNpy(kTmp + name);
    ASSERT_EQ(a.shape, (std::vector<size_t>{3, 4})) << name;
    for (size_t i = 0; i < 12; ++i) EXPECT_EQ(a.values[i], static_cast<double>(i)) << name;
  }
  const std::string bytes = ReadWholeFile(kTmp + "fortran.npy", "array");
  EXPECT_TRUE(ParseNpyHeader(bytes, "fortran.npy", "").fortran_order);
}

TEST(Npy, RefusesOtherDtypesNamingFileFieldAndValue) {
  Numpy("dtypes",
        "np.save(tmp + 'big.npy', np.zeros(3, dtype='>f8'))\n"
        "np.save(tmp + 'int.npy', np.zeros(3, dtype='<i8'))\n"
        "np.save(tmp + 'dict.npy', {'0': np.zeros((2, 4, 4))}, allow_pickle=True)\n");
  const std::string big = ErrorOf([] { ReadNpy(kTmp + "big.npy"); });
  EXPECT_NE(big.find("big.npy"), std::string::npos) << big;
  EXPECT_NE(big.find("field 'descr'"), std::string::npos) << big;
  EXPECT_NE(big.find("'>f8'"), std::string::npos) << big;
  EXPECT_NE(big.find("big-endian"), std::string::npos) << big;
  const std::string integer = ErrorOf([] { ReadNpy(kTmp + "int.npy"); });
  EXPECT_NE(integer.find("'<i8'"), std::string::npos) << integer;
  const std::string pickled = ErrorOf([] { ReadNpy(kTmp + "dict.npy"); });
  EXPECT_NE(pickled.find("'|O'"), std::string::npos) << pickled;
  EXPECT_NE(pickled.find("pickled"), std::string::npos) << pickled;
}

TEST(Npy, RefusesTruncatedAndForeignFiles) {
  Numpy("whole", "np.save(tmp + 'whole.npy', np.ones((10, 17)))\n");
  const std::string bytes = ReadWholeFile(kTmp + "whole.npy", "array");
  // cut in the data, in the header, and not an array at all
  const std::string data_cut = ErrorOf([&] { ParseNpy(bytes.substr(0, 500), "cut.npy", "x"); });
  EXPECT_NE(data_cut.find("cut.npy: field 'x.data'"), std::string::npos) << data_cut;
  EXPECT_NE(data_cut.find("truncated"), std::string::npos) << data_cut;
  EXPECT_NE(data_cut.find("(10, 17)"), std::string::npos) << data_cut;
  const std::string header_cut = ErrorOf([&] { ParseNpy(bytes.substr(0, 40), "cut.npy", ""); });
  EXPECT_NE(header_cut.find("field 'header'"), std::string::npos) << header_cut;
  EXPECT_NE(header_cut.find("truncated"), std::string::npos) << header_cut;
  const std::string foreign = ErrorOf([] { ParseNpy("just text", "text.npy", ""); });
  EXPECT_NE(foreign.find("text.npy"), std::string::npos) << foreign;
  EXPECT_NE(foreign.find("magic"), std::string::npos) << foreign;
}

TEST(Npz, ReadsStoredAndCompressedArchives) {
  Numpy("npz",
        "a = np.arange(32.0).reshape(2, 4, 4)\n"
        "b = np.array([0.5, 0.25], dtype='<f4')\n"
        "np.savez(tmp + 'plain.npz', poses=a, scores=b)\n"
        "np.savez_compressed(tmp + 'compressed.npz', poses=a, scores=b)\n");
  for (const char* name : {"plain.npz", "compressed.npz"}) {
    const NpzFile npz(kTmp + name);
    EXPECT_EQ(npz.keys(), (std::vector<std::string>{"poses", "scores"})) << name;
    const NumpyArray poses = npz.Get("poses");
    ASSERT_EQ(poses.shape, (std::vector<size_t>{2, 4, 4}));
    EXPECT_EQ(poses.values[31], 31.0);
    EXPECT_EQ(npz.Get("scores").values, (std::vector<double>{0.5, 0.25}));
    const std::string missing = ErrorOf([&] { npz.Get("widths"); });
    EXPECT_NE(missing.find(std::string(name) + ": field 'widths'"), std::string::npos) << missing;
    EXPECT_NE(missing.find("poses, scores"), std::string::npos) << missing;
  }
}

TEST(Npz, RefusesTruncatedArchivesNamingTheFile) {
  Numpy("npz_big", "np.savez(tmp + 'big.npz', poses=np.ones((200, 4, 4)))\n");
  const std::string bytes = ReadWholeFile(kTmp + "big.npz", "archive");
  for (const size_t keep : {bytes.size() / 2, bytes.size() - 10, size_t{20}}) {
    const std::string path = kTmp + "cut_" + std::to_string(keep) + ".npz";
    std::ofstream(path, std::ios::binary) << bytes.substr(0, keep);
    const std::string message = ErrorOf([&] { NpzFile npz(path); });
    EXPECT_NE(message.find(path), std::string::npos) << keep << ": " << message;
  }
  const std::string not_zip = test::Write("text.npz", "not a zip archive\n");
  EXPECT_NE(ErrorOf([&] { NpzFile npz(not_zip); }).find("not a readable .npz"), std::string::npos);
}

// A member whose headers claim 4 GiB (a fuzzer's find: the claim was allocated before a byte
// was read) is refused by its claim, before any buffer that size exists.
TEST(Npz, RefusesAMemberThatClaimsMoreThanTheInputLimit) {
  Numpy("npz_claims",
        "import io, struct, zipfile\n"
        "out = io.BytesIO()\n"
        "with zipfile.ZipFile(out, 'w', zipfile.ZIP_STORED) as z:\n"
        "    z.writestr('poses.npy', b'x' * 100)\n"
        "b = bytearray(out.getvalue())\n"
        "for sig, at in ((b'PK\\x03\\x04', 22), (b'PK\\x01\\x02', 24)):\n"
        "    struct.pack_into('<I', b, b.find(sig) + at, 0xFFFFFFF0)\n"
        "open(tmp + 'claims.npz', 'wb').write(b)\n");
  const std::string message = ErrorOf([] { NpzFile npz(kTmp + "claims.npz"); });
  EXPECT_NE(message.find("claims.npz: field 'poses'"), std::string::npos) << message;
  EXPECT_NE(message.find("claims 4294967280 bytes uncompressed"), std::string::npos) << message;
}

TEST(NpyDict, ReadsAPickledDictOfArraysInItsOrder) {
  Numpy("dict_ok",
        "d = {np.float64(2.0): np.arange(6, dtype='<f4').reshape(2, 3), 5: np.ones(2),\n"
        "     'name': np.asfortranarray(np.arange(6.0).reshape(2, 3)), np.int64(-1): np.zeros(0)}\n"
        "np.save(tmp + 'dict_ok.npy', d)\n"
        "np.savez(tmp + 'dict_ok.npz', grasps=d)\n"
        "import pickle\n"
        "a = np.empty((), dtype=object); a[()] = d\n"
        "import numpy.lib.format as f\n"
        "with open(tmp + 'dict_p5.npy', 'wb') as out:\n"
        "    f.write_array_header_1_0(out, {'descr': '|O', 'fortran_order': False, 'shape': ()})\n"
        "    pickle.dump(a, out, protocol=5)\n");
  for (const char* name : {"dict_ok.npy", "dict_p5.npy"}) {
    const std::vector<NamedArray> arrays =
        ParseNpyDict(ReadWholeFile(kTmp + name, "array"), name, "");
    ASSERT_EQ(arrays.size(), 4u) << name;
    EXPECT_EQ(arrays[0].name, "2");
    EXPECT_EQ(arrays[0].array.shape, (std::vector<size_t>{2, 3}));
    EXPECT_EQ(arrays[0].array.values, (std::vector<double>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(arrays[1].name, "5");
    EXPECT_EQ(arrays[1].array.values, (std::vector<double>{1, 1}));
    EXPECT_EQ(arrays[2].name, "name");
    EXPECT_EQ(arrays[2].array.values, (std::vector<double>{0, 1, 2, 3, 4, 5}));  // C order
    EXPECT_EQ(arrays[3].name, "-1");
    EXPECT_TRUE(arrays[3].array.values.empty());
  }
  const std::vector<NamedArray> from_npz = NpzFile(kTmp + "dict_ok.npz").GetDict("grasps");
  EXPECT_EQ(from_npz.size(), 4u);
}

TEST(NpyDict, RefusesAnythingButPlainDataAndFloatArrays) {
  Numpy("dict_bad",
        "import fractions\n"
        "np.save(tmp + 'dict_list.npy', [np.zeros(2)], allow_pickle=True)\n"
        "np.save(tmp + 'dict_object.npy', {'a': np.zeros(2), 'b': fractions.Fraction(1, 3)})\n"
        "import pickle, numpy.lib.format as f\n"
        "a = np.empty((), dtype=object); a[()] = {'a': np.zeros(2), 'b': {1, 2}}\n"
        "with open(tmp + 'dict_set.npy', 'wb') as out:\n"
        "    f.write_array_header_1_0(out, {'descr': '|O', 'fortran_order': False, 'shape': ()})\n"
        "    pickle.dump(a, out, protocol=4)\n"
        "np.save(tmp + 'dict_int.npy', {'a': np.zeros(2, dtype='<i8')})\n"
        "np.save(tmp + 'plain.npy', np.zeros(2))\n");
  auto error = [](const std::string& name) {
    return ErrorOf([&] { ParseNpyDict(ReadWholeFile(kTmp + name, "array"), name, "grasps"); });
  };
  // a list saved as an object array of arrays
  EXPECT_NE(error("dict_list.npy").find("dict_list.npy"), std::string::npos);
  EXPECT_NE(error("dict_object.npy").find("field 'grasps.[b]'"), std::string::npos)
      << error("dict_object.npy");
  EXPECT_NE(error("dict_set.npy").find("field 'grasps.pickle'"), std::string::npos)
      << error("dict_set.npy");
  EXPECT_NE(error("dict_set.npy").find("is not read"), std::string::npos) << error("dict_set.npy");
  EXPECT_NE(error("dict_int.npy").find("dtype '<i8'"), std::string::npos) << error("dict_int.npy");
  EXPECT_NE(error("plain.npy").find("expected a pickled dict"), std::string::npos)
      << error("plain.npy");
  // a cut pickle
  const std::string bytes = ReadWholeFile(kTmp + "dict_object.npy", "array");
  EXPECT_NE(ErrorOf([&] {
              ParseNpyDict(bytes.substr(0, bytes.size() - 30), "cut.npy", "g");
            }).find("cut.npy: field 'g.pickle'"),
            std::string::npos);
}

}  // namespace
}  // namespace sagat
