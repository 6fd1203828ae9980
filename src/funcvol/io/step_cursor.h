// io/step_cursor: the one way to read the steps of a .fvol file for evaluation. Steps are read in
// increasing order; after advance(last, keep) the cursor's Sequence holds frames 0..last, and the
// functions of every frame from T_I(keep) — the I-frame that step `keep` builds on (paper Eq. 2)
// — to `last`: exactly what evaluating any step in [keep, last] needs. Earlier frames keep their
// stats but not their functions, so memory stays that of one group of frames, however long the
// series: an I-frame at or before `keep` frees what came before it as it is read. Used by every
// command that reads steps in order (verify, export, render, hierarchy, eval, slice, through
// read_sequence_through). The viewer, which jumps to any step, holds the whole sequence instead.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "funcvol/codec/sequence.h"
#include "funcvol/io/container.h"

namespace funcvol {

class StepCursor {
 public:
  // Opens and validates the container (ContainerReader); reads no frame yet.
  explicit StepCursor(const std::filesystem::path& file);

  const SequenceInfo& info() const { return sequence_.info; }
  std::size_t steps() const { return reader_.frame_count(); }
  ContainerReader& reader() { return reader_; }
  // Reads the frames up to `last` not read yet and frees the functions before T_I(keep).
  // Throws Error naming the file when last is out of range, keep > last, or keep goes back.
  const Sequence& advance(std::size_t last, std::size_t keep);
  // The frames to evaluate step t.
  const Sequence& advance(std::size_t t) { return advance(t, t); }
  const Sequence& sequence() const { return sequence_; }
  // Takes the sequence out; the cursor is spent (call nothing on it afterwards).
  Sequence release() { return std::move(sequence_); }

 private:
  void free_before(std::size_t frame);  // frees the functions of frames [keep_, frame)

  ContainerReader reader_;
  Sequence sequence_;
  std::size_t keep_ = 0;  // functions before frame keep_ are freed
};

}  // namespace funcvol
