#pragma once
// Observation codes: RINEX 2 two-character codes mapped to RINEX 3 three-character ones, and a
// check that a RINEX 3 code is one the format defines (RINEX 3.04 section 5.1, table A2-A9).
#include "slipguard/gnss/types.h"

#include <string>
#include <vector>

namespace slipguard::gnss {

/// True for a RINEX 3 code "tba": t in C L D S, b a band digit 1..9, a an attribute letter;
/// or a channel-number pseudo observable "X1" (RINEX 3.04 appendix, written by Septentrio).
bool isKnownRinex3Code(const std::string& code);

/// Maps the RINEX 2 observation types of a file (its "# / TYPES OF OBSERV" list, in order) to
/// RINEX 3 codes for one system. The choices (RTKLIB's where it has one):
///   GPS:     C1->C1C  P1->C1W  L1/D1/S1->?1C;  P2->C2W;  L2/D2/S2->?2W when the file has P2,
///            else ?2X with C2->C2X (L2C tracking; before RINEX 2.12 C2 meant L2C);
///            C5/L5/D5/S5->?5X.
///   GLONASS: C1->C1C  P1->C1P  ?1->?1C;  C2->C2C  P2->C2P;  ?2->?2P when P2 is present else ?2C.
///   Galileo: band b (1 5 6 7 8) -> ?bX.   QZSS: 1->?1C, 2->?2X, 5->?5X.   SBAS: 1->?1C, 5->?5X.
///   BeiDou:  1->?2I (B1I, RINEX 2.12 convention of "1"), 7->?7I, 6->?6I.
/// A code the mapping does not know (or a second code mapping onto an already used name) maps to
/// "" and its column is skipped; `unknown` collects those for a warning.
std::vector<std::string> mapRinex2Codes(char system, const std::vector<std::string>& rinex2Codes,
                                        std::vector<std::string>* unknown = nullptr);

/// A RINEX 3.04 header's observation types from what `epochs` hold: per system the codes seen,
/// in RINEX order (by band, then attribute, then C L D S within a signal: the order convbin
/// writes), the file system ('M' for several), and TIME OF FIRST OBS (decoders of binary
/// streams, which carry no header, write their RINEX with it).
void setObservedTypes(ObservationHeader& header, const std::vector<ObservationEpoch>& epochs);

}  // namespace slipguard::gnss
