#include "duet/error.hpp"
#include "duet/ik/constraint_block.hpp"

namespace duet::ik {

void BlockSlice::set_free() {
  if (place_.kind == BlockKind::Rows) C().setZero();
  lower().setConstant(-qp::kInf);
  upper().setConstant(qp::kInf);
}

BlockLayout::BlockLayout(const ConstraintBlocks& blocks, int nv) {
  places_.reserve(blocks.size());
  for (const auto& b : blocks) {
    BlockPlace p;
    p.kind = b->kind();
    p.size = b->size();
    if (p.size < 0) throw InputError("ik constraint blocks", std::string(b->name()), "size must be >= 0");
    if (p.kind == BlockKind::Rows) {
      p.offset = rows_;
      rows_ += p.size;
      if (b->relaxable()) {
        p.relax_last = b->relax_last();
        p.slack = 0;  // numbered below
      }
    } else {
      if (b->relaxable()) throw InputError("ik constraint blocks", std::string(b->name()), "only rows can be relaxed");
      p.offset = bounds_;
      bounds_ += p.size;
      if (bounds_ > nv) throw InputError("ik constraint blocks", std::string(b->name()), "bounds past the last variable");
    }
    places_.push_back(p);
  }
  // slack columns: the blocks relaxed first, then those relaxed last, each in registration order
  for (const bool last : {false, true}) {
    for (BlockPlace& p : places_) {
      if (p.slack < 0 || p.relax_last != last) continue;
      p.slack = slack_;
      slack_ += p.size;
    }
    if (!last) slack_first_ = slack_;
  }
}

}  // namespace duet::ik
