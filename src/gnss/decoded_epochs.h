#pragma once
// The hand-over of decoded epochs to a streaming reader (Rtcm3Decoder / UbxDecoder::takeEpochs):
// everything not yet taken, the last epoch copied and kept, because the decoders check each new
// epoch against it (time order) and date navigation words by it.
#include "slipguard/gnss/types.h"

#include <vector>

namespace slipguard::gnss::detail {

inline std::vector<ObservationEpoch> takeDecodedEpochs(std::vector<ObservationEpoch>& epochs, bool& lastHandedOver) {
  std::vector<ObservationEpoch> out;
  const std::size_t from = lastHandedOver && !epochs.empty() ? 1 : 0;
  if (epochs.size() <= from) return out;
  ObservationEpoch last = epochs.back();
  for (std::size_t i = from; i < epochs.size(); ++i) out.push_back(std::move(epochs[i]));
  epochs.clear();
  epochs.push_back(std::move(last));
  lastHandedOver = true;
  return out;
}

}  // namespace slipguard::gnss::detail
