#pragma once
// Reading DICOM attributes through DCMTK, shared by the io readers that parse DICOM (series,
// RT Plan, RT Structure Set). Internal to io: it exposes DCMTK types.
#include <dcmtk/config/osconfig.h>  // must come first
#include <dcmtk/dcmdata/dcitem.h>

#include <optional>
#include <string>
#include <vector>

namespace rvx::dicom {

// Registers the decoders once per process and silences DCMTK's own log: every problem is
// reported through the readers' messages instead.
void init_dcmtk();

// Text as UTF-8: valid UTF-8 stays, anything else is taken as ISO 8859-1 (ISO_IR 100, the most
// common SpecificCharacterSet besides ASCII), so names like "Schädel" reach JSON intact.
std::string to_utf8(const std::string& in);
// The attribute's value(s) as text (multiple values joined by '\'), trailing blanks and NULs
// removed, as UTF-8; empty when absent.
std::string get_string(DcmItem* item, const DcmTagKey& key);
// The first n values as finite numbers; false (out untouched) when absent, short or invalid.
bool get_doubles(DcmItem* item, const DcmTagKey& key, double* out, int n);
bool get_double(DcmItem* item, const DcmTagKey& key, double& out);
int get_int(DcmItem* item, const DcmTagKey& key, int fallback);
// Present but unparsable (a bad VR or value, e.g. NumberOfFrames "1A") is an error, not a default.
bool has_bad_int(DcmItem* item, const DcmTagKey& key);
DcmItem* sequence_item(DcmItem* item, const DcmTagKey& seq, int index = 0);

// Decimal string values ("1.5\-2\3e2"): nullopt when a value is not a number; NaN and infinity
// are returned as such, for the caller to refuse by name.
std::optional<std::vector<double>> parse_decimals(const std::string& text);

}  // namespace rvx::dicom
