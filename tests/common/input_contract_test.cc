// The exit-2 contract at the readers every file goes through: non-regular files, non-UTF-8
// text, duplicate keys and out-of-range numbers are InputErrors naming the file.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sagat/common/internal/json_reader.h"
#include "sagat/common/internal/yaml_fields.h"
#include "sagat/common/read_file.h"
#include "tests/test_util.h"

namespace sagat {
namespace {

using test::ErrorOf;
using test::Write;

TEST(InputContract, NonRegularFilesAreRefusedBeforeReading) {
  std::string e = ErrorOf([] { ReadWholeFile(::testing::TempDir(), "object file"); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  e = ErrorOf([] { ReadWholeFile("/dev/zero", "results file"); });  // would read forever
  EXPECT_NE(e.find("/dev/zero: the results file is not a regular file"), std::string::npos) << e;
  e = ErrorOf([] { ReadWholeFile(::testing::TempDir() + "absent.yaml", "task file"); });
  EXPECT_NE(e.find("no such task file"), std::string::npos) << e;
  e = ErrorOf([] { ReadWholeFile(std::string(100000, 'x'), "task file"); });
  EXPECT_NE(e.find("cannot open task file"), std::string::npos) << e.substr(0, 400);
  EXPECT_LT(e.size(), 1000u);  // the path is shortened in the message
}

TEST(InputContract, TextThatIsNotUtf8IsRefusedNamingTheLine) {
  EXPECT_EQ(FindInvalidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8d\xb5"), std::string::npos);
  EXPECT_EQ(FindInvalidUtf8("ab\xc0\x80"), 2u);    // overlong
  EXPECT_EQ(FindInvalidUtf8("\xed\xa0\x80"), 0u);  // a surrogate
  EXPECT_EQ(FindInvalidUtf8("x\xff"), 1u);         // never in UTF-8
  EXPECT_EQ(FindInvalidUtf8("\xe2\x82"), 0u);      // truncated
  const std::string path = Write("latin1.yaml", "name: mug\ndescription: caf\xe9\n");
  const std::string e = ErrorOf([&] { internal::YamlFields::Load(path); });
  EXPECT_NE(e.find("latin1.yaml: field 'line 2'"), std::string::npos) << e;
  EXPECT_NE(e.find("not UTF-8"), std::string::npos) << e;
}

TEST(InputContract, YamlKeysGivenTwiceAreRefused) {
  std::string path = Write("twice.yaml", "name: a\ndensity: 100\nname: b\n");
  std::string e = ErrorOf([&] { internal::YamlFields::Load(path); });
  EXPECT_NE(e.find("twice.yaml: field 'name'"), std::string::npos) << e;
  EXPECT_NE(e.find("given twice (line 3)"), std::string::npos) << e;
  path = Write("nested_twice.yaml", "name: a\nmesh: {file: m.obj, scale: 1, scale: 2}\n");
  e = ErrorOf([&] { internal::YamlFields::Load(path); });
  EXPECT_NE(e.find("field 'mesh.scale'"), std::string::npos) << e;
  e = ErrorOf([&] { internal::YamlFields::Load(::testing::TempDir()); });
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
}

TEST(InputContract, JsonKeysGivenTwiceHugeNumbersAndBadUtf8AreRefused) {
  std::string e = ErrorOf(
      [] { internal::ParseJson(R"({"id": "a", "seed": 1, "id": "b"})", "j.jsonl", "line 4"); });
  EXPECT_NE(e.find("j.jsonl: field 'line 4: id'"), std::string::npos) << e;
  EXPECT_NE(e.find("given twice"), std::string::npos) << e;
  // a duplicate in a nested object, while equal keys in sibling objects are fine
  EXPECT_NO_THROW(internal::ParseJson(R"({"a": {"x": 1}, "b": {"x": 2}})", "f.json"));
  e = ErrorOf([] { internal::ParseJson(R"({"a": {"x": 1, "x": 2}})", "f.json"); });
  EXPECT_NE(e.find("field 'x'"), std::string::npos) << e;
  e = ErrorOf([] { internal::ParseJson(R"({"particles": 1e400})", "big.json"); });
  EXPECT_NE(e.find("big.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  e = ErrorOf([] { internal::ParseJson("{\"id\": \"caf\xe9\"}", "latin1.json"); });
  EXPECT_NE(e.find("latin1.json"), std::string::npos) << e;
  e = ErrorOf([] { internal::ParseJson(R"({"id": "a")", "torn.json"); });
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

}  // namespace
}  // namespace sagat
