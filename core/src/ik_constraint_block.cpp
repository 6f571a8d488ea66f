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
        p.slack = slack_;
        p.relax_last = b->relax_last();
        slack_ += p.size;
      }
    } else {
      if (b->relaxable()) throw InputError("ik constraint blocks", std::string(b->name()), "only rows can be relaxed");
      p.offset = bounds_;
      bounds_ += p.size;
      if (bounds_ > nv) throw InputError("ik constraint blocks", std::string(b->name()), "bounds past the last variable");
    }
    places_.push_back(p);
  }
}

}  // namespace duet::ik
