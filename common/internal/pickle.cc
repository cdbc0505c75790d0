#include "sagat/common/internal/pickle.h"

#include <cstdio>
#include <cstring>
#include <map>

#include "sagat/common/error.h"

namespace sagat::internal {
namespace {

using Kind = PickleValue::Kind;

PickleRef Make(Kind kind) {
  auto value = std::make_shared<PickleValue>();
  value->kind = kind;
  return value;
}

// The pickle machine: a stack with marks and a memo, fed one opcode at a time.
class PickleReader {
 public:
  PickleReader(const std::string& bytes, const std::string& file, const std::string& field)
      : bytes_(bytes), file_(file), field_(field) {}

  PickleRef Run() {
    while (true) {
      opcode_at_ = at_;
      const unsigned char op = Byte();
      if (op == '.') break;  // STOP
      Step(op);
    }
    if (stack_.size() != 1)
      Fail("the stream ends with " + std::to_string(stack_.size()) + " values");
    return stack_.back();
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    ThrowInputError(file_, field_, "pickle at byte " + std::to_string(opcode_at_) + ": " + what);
  }

  unsigned char Byte() {
    if (at_ >= bytes_.size()) Fail("truncated");
    return static_cast<unsigned char>(bytes_[at_++]);
  }
  // `count` bytes as an unsigned little-endian number
  uint64_t Unsigned(size_t count) {
    uint64_t value = 0;
    for (size_t i = 0; i < count; ++i) value |= static_cast<uint64_t>(Byte()) << (8 * i);
    return value;
  }
  std::string Take(uint64_t count) {
    if (count > bytes_.size() - at_)
      Fail("truncated: " + std::to_string(count) + " bytes announced");
    std::string s = bytes_.substr(at_, count);
    at_ += count;
    return s;
  }
  std::string Line() {
    const size_t end = bytes_.find('\n', at_);
    if (end == std::string::npos) Fail("truncated line");
    std::string s = bytes_.substr(at_, end - at_);
    at_ = end + 1;
    return s;
  }

  void Push(PickleRef value) { stack_.push_back(std::move(value)); }
  PickleRef Pop() {
    if (stack_.size() <= Floor()) Fail("stack underflow");
    PickleRef value = stack_.back();
    stack_.pop_back();
    return value;
  }
  PickleRef& Top() {
    if (stack_.size() <= Floor()) Fail("stack underflow");
    return stack_.back();
  }
  size_t Floor() const { return marks_.empty() ? 0 : marks_.back(); }
  // the values above the last mark, which is removed
  std::vector<PickleRef> PopToMark() {
    if (marks_.empty()) Fail("no mark");
    const size_t mark = marks_.back();
    marks_.pop_back();
    std::vector<PickleRef> values(stack_.begin() + static_cast<long>(mark), stack_.end());
    stack_.resize(mark);
    return values;
  }
  PickleRef Sequence(Kind kind, std::vector<PickleRef> items) {
    PickleRef value = Make(kind);
    value->items = std::move(items);
    return value;
  }
  PickleRef Scalar(Kind kind, int64_t integer, double real = 0) {
    PickleRef value = Make(kind);
    value->integer = integer;
    value->real = real;
    return value;
  }
  PickleRef Text(Kind kind, std::string text) {
    PickleRef value = Make(kind);
    value->text = std::move(text);
    return value;
  }
  void Append(const std::vector<PickleRef>& items) {
    PickleRef& list = Top();
    if (list->kind != Kind::kList) Fail("APPEND to something that is not a list");
    list->items.insert(list->items.end(), items.begin(), items.end());
  }
  void SetItems(const std::vector<PickleRef>& pairs) {
    PickleRef& dict = Top();
    if (dict->kind != Kind::kDict || pairs.size() % 2 != 0) Fail("SETITEMS on a non-dict");
    dict->items.insert(dict->items.end(), pairs.begin(), pairs.end());
  }
  PickleRef Memo(uint64_t index) {
    const auto found = memo_.find(index);
    if (found == memo_.end()) Fail("memo " + std::to_string(index) + " was never stored");
    return found->second;
  }

  void Step(unsigned char op) {
    switch (op) {
      case 0x80:  // PROTO
        Byte();
        return;
      case 0x95:  // FRAME
        Unsigned(8);
        return;
      case 'N':  // NONE
        return Push(Make(Kind::kNone));
      case 0x88:  // NEWTRUE
        return Push(Scalar(Kind::kBool, 1));
      case 0x89:  // NEWFALSE
        return Push(Scalar(Kind::kBool, 0));
      case 'K':  // BININT1
        return Push(Scalar(Kind::kInt, static_cast<int64_t>(Unsigned(1))));
      case 'M':  // BININT2
        return Push(Scalar(Kind::kInt, static_cast<int64_t>(Unsigned(2))));
      case 'J':  // BININT
        return Push(Scalar(Kind::kInt, static_cast<int32_t>(static_cast<uint32_t>(Unsigned(4)))));
      case 0x8a: {  // LONG1
        const size_t n = Byte();
        if (n > 8) Fail("an integer of " + std::to_string(n) + " bytes");
        uint64_t v = Unsigned(n);
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~uint64_t{0} << (8 * n);  // sign
        return Push(Scalar(Kind::kInt, static_cast<int64_t>(v)));
      }
      case 'G': {  // BINFLOAT, big-endian
        uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = (bits << 8) | Byte();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        return Push(Scalar(Kind::kFloat, 0, v));
      }
      case 0x8c:  // SHORT_BINUNICODE
        return Push(Text(Kind::kText, Take(Unsigned(1))));
      case 'X':  // BINUNICODE
        return Push(Text(Kind::kText, Take(Unsigned(4))));
      case 0x8d:  // BINUNICODE8
        return Push(Text(Kind::kText, Take(Unsigned(8))));
      case 'C':  // SHORT_BINBYTES
        return Push(Text(Kind::kBytes, Take(Unsigned(1))));
      case 'B':  // BINBYTES
        return Push(Text(Kind::kBytes, Take(Unsigned(4))));
      case 0x8e:  // BINBYTES8
      case 0x96:  // BYTEARRAY8 (protocol 5: NumPy arrays in band)
        return Push(Text(Kind::kBytes, Take(Unsigned(8))));
      case 'c': {  // GLOBAL
        const std::string module = Line();
        return Push(Text(Kind::kGlobal, module + " " + Line()));
      }
      case 0x93: {  // STACK_GLOBAL
        const PickleRef name = Pop(), module = Pop();
        if (name->kind != Kind::kText || module->kind != Kind::kText)
          Fail("STACK_GLOBAL of non-strings");
        return Push(Text(Kind::kGlobal, module->text + " " + name->text));
      }
      case '(':  // MARK
        marks_.push_back(stack_.size());
        return;
      case ')':  // EMPTY_TUPLE
        return Push(Make(Kind::kTuple));
      case 't':  // TUPLE
        return Push(Sequence(Kind::kTuple, PopToMark()));
      case 0x85:
      case 0x86:
      case 0x87: {  // TUPLE1, 2, 3
        std::vector<PickleRef> items(op - 0x84);
        for (size_t i = items.size(); i-- > 0;) items[i] = Pop();
        return Push(Sequence(Kind::kTuple, std::move(items)));
      }
      case ']':  // EMPTY_LIST
        return Push(Make(Kind::kList));
      case 'a': {  // APPEND
        const PickleRef item = Pop();
        return Append({item});
      }
      case 'e':  // APPENDS
        return Append(PopToMark());
      case '}':  // EMPTY_DICT
        return Push(Make(Kind::kDict));
      case 's': {  // SETITEM
        const PickleRef value = Pop(), key = Pop();
        return SetItems({key, value});
      }
      case 'u':  // SETITEMS
        return SetItems(PopToMark());
      case 'q':  // BINPUT
        memo_[Unsigned(1)] = Top();
        return;
      case 'r':  // LONG_BINPUT
        memo_[Unsigned(4)] = Top();
        return;
      case 0x94:  // MEMOIZE
        memo_[memo_.size()] = Top();
        return;
      case 'h':  // BINGET
        return Push(Memo(Unsigned(1)));
      case 'j':  // LONG_BINGET
        return Push(Memo(Unsigned(4)));
      case 'R': {  // REDUCE
        const PickleRef args = Pop(), callable = Pop();
        if (callable->kind != Kind::kGlobal || args->kind != Kind::kTuple)
          Fail("REDUCE of a non-global");
        return Push(Sequence(Kind::kCall, {callable, args}));
      }
      case 'b': {  // BUILD
        const PickleRef state = Pop();
        if (Top()->kind != Kind::kCall) Fail("BUILD on a value that no call made");
        Top()->state = state;
        return;
      }
      default: {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", op);
        Fail(std::string("opcode ") + hex + " is not read (only plain data and NumPy arrays are)");
      }
    }
  }

  const std::string& bytes_;
  const std::string& file_;
  const std::string& field_;
  size_t at_ = 0, opcode_at_ = 0;
  std::vector<PickleRef> stack_;
  std::vector<size_t> marks_;
  std::map<uint64_t, PickleRef> memo_;
};

}  // namespace

PickleRef ReadPickle(const std::string& bytes, const std::string& file, const std::string& field) {
  return PickleReader(bytes, file, field).Run();
}

}  // namespace sagat::internal
