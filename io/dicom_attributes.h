#pragma once
// Reading DICOM attributes through DCMTK, shared by the io readers that parse DICOM (series,
// RT Plan, RT Structure Set). Internal to io: it exposes DCMTK types.
#include <dcmtk/config/osconfig.h>  // must come first
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcitem.h>

#include "scene/result.h"

#include <memory>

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
// A string attribute read through a dcmrt getter, as UTF-8 and without the padding blanks.
std::string trimmed(const OFString& value);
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

// The kind of DICOM object a reader accepts: its SOP Class UID and the Modality that stands in
// for a missing SOP Class UID, and how messages name it ("an RT Plan").
struct ObjectKind {
  const char* sop_class_uid;
  const char* modality;
  const char* name;
};

// Loads `path` for a reader of `kind`: an error naming the file when it is absent, not readable
// DICOM, or another kind of object (named by what it is: "is an RT Dose (RTDOSE), not an RT Plan").
Result<std::unique_ptr<DcmFileFormat>> load_object(const std::string& path, const ObjectKind& kind);

}  // namespace rvx::dicom
