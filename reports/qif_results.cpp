#include "reports/qif_results.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "common/utf8_text.h"

namespace cadinspect {
namespace {

// Text from the inputs as XML character data: valid UTF-8 (invalid bytes as U+FFFD, as in
// result.json), markup characters escaped.
std::string Escape(const std::string& text) {
  std::string out;
  for (char c : ValidUtf8(text)) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        // XML 1.0 allows no control characters but tab and line ends.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') out += ' ';
        else out += c;
    }
  }
  return out;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v == 0.0 ? 0.0 : v);
  return buf;
}

// A stable version-4-shaped UUID from the inspection's identity (inputs, date, serial): the
// same inspection gives the same QPId, two inspections different ones.
std::string DocumentUuid(const InspectionResult& r) {
  const std::string key = r.inputs.cad_path + '\n' + r.inputs.scan_path + '\n' + r.inputs.tolerance_path + '\n' +
                          r.inputs.date_utc + '\n' + r.inputs.serial + '\n' + std::to_string(r.inputs.scan_points);
  auto fnv = [&](uint64_t h) {
    for (unsigned char c : key) h = (h ^ c) * 0x100000001b3ULL;
    return h;
  };
  const uint64_t a = fnv(0xcbf29ce484222325ULL), b = fnv(0x84222325cbf29ce4ULL);
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%08x-%04x-4%03x-%04x-%012llx", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xfff),
                static_cast<unsigned>(0x8000 | (b >> 48 & 0x3fff)),
                static_cast<unsigned long long>(b & 0xffffffffffffULL));
  return buf;
}

const char* CharacteristicStatus(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kRework: return "REWORK";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "INDETERMINATE";
  }
  return "UNDEFINED";
}
const char* InspectionStatus(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kRework: return "REWORK";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "UNKNOWN";
  }
  return "UNDEFINED";
}

// The worst verdict among a face's reasons whose code is one of codes; PASS when none.
Verdict ReasonVerdict(const FaceResult& face, std::initializer_list<ReasonCode> codes) {
  Verdict worst = Verdict::kPass;
  auto rank = [](Verdict v) { return v == Verdict::kFail ? 3 : v == Verdict::kInconclusive ? 2 : v == Verdict::kRework ? 1 : 0; };
  for (const VerdictReason& r : face.reasons) {
    for (ReasonCode code : codes) {
      if (r.code == code && rank(r.verdict) > rank(worst)) worst = r.verdict;
    }
  }
  return worst;
}

// One characteristic: its QIF element stem ("Flatness"), zone, measured value and status.
struct Characteristic {
  std::string stem;
  std::string name;
  double tolerance_mm = 0.0;
  double outer_disposition_mm = std::numeric_limits<double>::quiet_NaN();  // profile only
  double value_mm = std::numeric_limits<double>::quiet_NaN();
  double worst_positive_mm = std::numeric_limits<double>::quiet_NaN(), worst_negative_mm = worst_positive_mm;
  std::string status;
  int feature = 0;  // index into the faces
  int definition_id = 0, nominal_id = 0, item_id = 0, measurement_id = 0;
};

void AddFormCharacteristics(const FaceResult& f, int index, std::vector<Characteristic>* out) {
  const std::pair<const char*, const std::optional<double> FormTolerances::*> kForms[] = {
      {"Flatness", &FormTolerances::flatness_mm}, {"Cylindricity", &FormTolerances::cylindricity_mm},
      {"Circularity", &FormTolerances::circularity_mm}, {"Sphericity", &FormTolerances::sphericity_mm},
      {"SurfaceProfile", &FormTolerances::profile_mm}};
  for (const auto& [stem, member] : kForms) {
    const std::optional<double>& zone = f.tolerance.form.*member;
    if (!zone) continue;
    Characteristic c;
    c.stem = stem;
    c.name = "face " + std::to_string(f.id) + " " + (std::string(stem) == "SurfaceProfile" ? "profile" : stem);
    for (char& ch : c.name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    c.tolerance_mm = *zone;
    c.feature = index;
    if (!f.inspected) {
      c.status = "NOT_ANALYZED";
    } else if (f.form && f.form->fitted && std::isfinite(f.form->form_error_mm)) {
      c.value_mm = f.form->form_error_mm;
      c.status = CharacteristicStatus(ReasonVerdict(f, {ReasonCode::kForm}));
    } else {
      c.status = "INDETERMINATE";  // no fit: the form was not measured
    }
    out->push_back(c);
  }
}

Characteristic BandCharacteristic(const FaceResult& f, int index) {
  Characteristic c;
  c.stem = "SurfaceProfile";
  c.name = "face " + std::to_string(f.id) + " band";
  c.tolerance_mm = f.tolerance.upper_mm - f.tolerance.lower_mm;
  c.outer_disposition_mm = f.tolerance.upper_mm;
  c.feature = index;
  if (!f.inspected) {
    c.status = "NOT_ANALYZED";
    return c;
  }
  const DeviationStatistics& s = f.stats;
  if (s.non_outliers > 0 && std::isfinite(s.min_mm) && std::isfinite(s.max_mm)) {
    const double centre = 0.5 * (f.tolerance.upper_mm + f.tolerance.lower_mm);
    c.value_mm = 2.0 * std::max(s.max_mm - centre, centre - s.min_mm);
    c.worst_positive_mm = s.max_mm;
    c.worst_negative_mm = s.min_mm;
  }
  c.status = CharacteristicStatus(ReasonVerdict(f, {ReasonCode::kDeficit, ReasonCode::kExcess, ReasonCode::kCoverage,
                                                  ReasonCode::kTooFewPoints}));
  return c;
}

std::string ModelFormat(const std::string& cad_path) {
  std::string ext = std::filesystem::path(cad_path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (ext == ".IGS" || ext == ".IGES") return "IGES";
  if (ext == ".STP" || ext == ".STEP") return "STEP";
  return ext.empty() ? "UNKNOWN" : ext.substr(1);
}

}  // namespace

std::string QifResultsText(const InspectionResult& result) {
  int next_id = 0;
  auto id = [&] { return ++next_id; };
  const int standard_id = id(), part_id = id(), external_id = id(), model_id = id();
  const size_t nf = result.faces.size();
  std::vector<int> def(nf), nom(nf), item(nf), meas(nf);
  for (size_t i = 0; i < nf; ++i) def[i] = id(), nom[i] = id(), item[i] = id(), meas[i] = id();
  std::vector<Characteristic> chars;
  for (size_t i = 0; i < nf; ++i) {
    chars.push_back(BandCharacteristic(result.faces[i], static_cast<int>(i)));
    AddFormCharacteristics(result.faces[i], static_cast<int>(i), &chars);
  }
  for (Characteristic& c : chars) c.definition_id = id(), c.nominal_id = id(), c.item_id = id(), c.measurement_id = id();
  const int results_id = id(), component_id = id();

  const std::string status = InspectionStatus(result.verdict);
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<QIFDocument xmlns=\"http://qifstandards.org/xsd/qif3\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "versionQIF=\"3.0.0\" idMax=\"" + std::to_string(next_id) + "\">\n";
  x += "  <QPId>" + DocumentUuid(result) + "</QPId>\n";
  x += "  <Version><TimeCreated>" + Escape(result.inputs.date_utc) + "</TimeCreated></Version>\n";
  x += "  <Header><Application><Name>CADInspect " + Escape(result.inputs.program_version) +
       "</Name><Organization>CADInspect</Organization></Application></Header>\n";
  x += "  <StandardsDefinitions n=\"1\"><Standard id=\"" + std::to_string(standard_id) +
       "\"><Organization><StandardsOrganizationEnum>ISO</StandardsOrganizationEnum></Organization>"
       "<Designator>1101</Designator><Year>2017</Year></Standard></StandardsDefinitions>\n";
  x += "  <FileUnits><PrimaryUnits>"
       "<AngularUnit><SIUnitName>radian</SIUnitName><UnitName>degree</UnitName><UnitConversion><Factor>0.0174532925199433"
       "</Factor></UnitConversion></AngularUnit>"
       "<LinearUnit><SIUnitName>meter</SIUnitName><UnitName>mm</UnitName><UnitConversion><Factor>0.001</Factor>"
       "</UnitConversion></LinearUnit></PrimaryUnits></FileUnits>\n";
  const std::string model_name = std::filesystem::path(result.inputs.cad_path).filename().string();
  x += "  <Product><PartSet n=\"1\"><Part id=\"" + std::to_string(part_id) + "\"><ModelNumber>" +
       Escape(result.inputs.spec_name.empty() ? model_name : result.inputs.spec_name) + "</ModelNumber>"
       "<DefinitionExternal id=\"" + std::to_string(external_id) + "\" n=\"1\"><DigitalModel id=\"" +
       std::to_string(model_id) + "\"><Name>" + Escape(model_name) + "</Name><File><Name>" +
       Escape(result.inputs.cad_path) + "</Name><Format><OtherDigitalModelFormat>" + ModelFormat(result.inputs.cad_path) +
       "</OtherDigitalModelFormat></Format></File></DigitalModel></DefinitionExternal></Part></PartSet></Product>\n";

  x += "  <Features>\n    <FeatureDefinitions n=\"" + std::to_string(nf) + "\">\n";
  for (size_t i = 0; i < nf; ++i) x += "      <OtherSurfaceFeatureDefinition id=\"" + std::to_string(def[i]) + "\"/>\n";
  x += "    </FeatureDefinitions>\n    <FeatureNominals n=\"" + std::to_string(nf) + "\">\n";
  for (size_t i = 0; i < nf; ++i) {
    x += "      <OtherSurfaceFeatureNominal id=\"" + std::to_string(nom[i]) + "\"><FeatureDefinitionId>" +
         std::to_string(def[i]) + "</FeatureDefinitionId></OtherSurfaceFeatureNominal>\n";
  }
  x += "    </FeatureNominals>\n    <FeatureItems n=\"" + std::to_string(nf) + "\">\n";
  for (size_t i = 0; i < nf; ++i) {
    const FaceResult& f = result.faces[i];
    const std::string name = "Face " + std::to_string(f.id) + (f.name.empty() ? "" : " " + f.name) + " (" + ToString(f.type) + ")";
    x += "      <OtherSurfaceFeatureItem id=\"" + std::to_string(item[i]) + "\"><FeatureNominalId>" +
         std::to_string(nom[i]) + "</FeatureNominalId><FeatureName>" + Escape(name) + "</FeatureName>"
         "<DeterminationMode><Checked><CheckDetails><Measured/></CheckDetails></Checked></DeterminationMode>"
         "</OtherSurfaceFeatureItem>\n";
  }
  x += "    </FeatureItems>\n  </Features>\n";

  const std::string nc = std::to_string(chars.size());
  x += "  <Characteristics>\n    <FormalStandardId>" + std::to_string(standard_id) + "</FormalStandardId>\n";
  x += "    <CharacteristicDefinitions n=\"" + nc + "\">\n";
  for (const Characteristic& c : chars) {
    x += "      <" + c.stem + "CharacteristicDefinition id=\"" + std::to_string(c.definition_id) + "\"><ToleranceValue>" +
         Number(c.tolerance_mm) + "</ToleranceValue>";
    if (std::isfinite(c.outer_disposition_mm)) x += "<OuterDisposition>" + Number(c.outer_disposition_mm) + "</OuterDisposition>";
    x += "</" + c.stem + "CharacteristicDefinition>\n";
  }
  x += "    </CharacteristicDefinitions>\n    <CharacteristicNominals n=\"" + nc + "\">\n";
  for (const Characteristic& c : chars) {
    x += "      <" + c.stem + "CharacteristicNominal id=\"" + std::to_string(c.nominal_id) + "\"><CharacteristicDefinitionId>" +
         std::to_string(c.definition_id) + "</CharacteristicDefinitionId></" + c.stem + "CharacteristicNominal>\n";
  }
  x += "    </CharacteristicNominals>\n    <CharacteristicItems n=\"" + nc + "\">\n";
  for (const Characteristic& c : chars) {
    x += "      <" + c.stem + "CharacteristicItem id=\"" + std::to_string(c.item_id) + "\"><Name>" + Escape(c.name) +
         "</Name><FeatureItemIds n=\"1\"><Id>" + std::to_string(item[static_cast<size_t>(c.feature)]) +
         "</Id></FeatureItemIds><CharacteristicNominalId>" + std::to_string(c.nominal_id) +
         "</CharacteristicNominalId></" + c.stem + "CharacteristicItem>\n";
  }
  x += "    </CharacteristicItems>\n  </Characteristics>\n";

  x += "  <Results>\n    <MeasurementResultsSet n=\"1\">\n      <MeasurementResults id=\"" + std::to_string(results_id) + "\">\n";
  x += "        <MeasuredFeatures n=\"" + std::to_string(nf) + "\">\n";
  for (size_t i = 0; i < nf; ++i) {
    x += "          <OtherSurfaceFeatureMeasurement id=\"" + std::to_string(meas[i]) + "\"><FeatureItemId>" +
         std::to_string(item[i]) + "</FeatureItemId></OtherSurfaceFeatureMeasurement>\n";
  }
  x += "        </MeasuredFeatures>\n        <MeasuredCharacteristics><CharacteristicMeasurements n=\"" + nc + "\">\n";
  for (const Characteristic& c : chars) {
    x += "          <" + c.stem + "CharacteristicMeasurement id=\"" + std::to_string(c.measurement_id) +
         "\"><Status><CharacteristicStatusEnum>" + c.status + "</CharacteristicStatusEnum></Status><CharacteristicItemId>" +
         std::to_string(c.item_id) + "</CharacteristicItemId><FeatureMeasurementIds n=\"1\"><Id>" +
         std::to_string(meas[static_cast<size_t>(c.feature)]) + "</Id></FeatureMeasurementIds>";
    if (std::isfinite(c.value_mm)) x += "<Value>" + Number(c.value_mm) + "</Value>";
    if (std::isfinite(c.worst_positive_mm)) {
      x += "<WorstPositiveDeviation>" + Number(c.worst_positive_mm) + "</WorstPositiveDeviation><WorstNegativeDeviation>" +
           Number(c.worst_negative_mm) + "</WorstNegativeDeviation>";
    }
    x += "</" + c.stem + "CharacteristicMeasurement>\n";
  }
  x += "        </CharacteristicMeasurements></MeasuredCharacteristics>\n";
  x += "        <InspectionStatus><InspectionStatusEnum>" + status + "</InspectionStatusEnum></InspectionStatus>\n";
  x += "        <ActualComponentIds n=\"1\"><Id>" + std::to_string(component_id) + "</Id></ActualComponentIds>\n";
  x += "      </MeasurementResults>\n    </MeasurementResultsSet>\n";
  x += "    <ActualComponentSets n=\"1\"><ActualComponentSet n=\"1\"><ActualComponent id=\"" + std::to_string(component_id) + "\">";
  if (!result.inputs.serial.empty()) x += "<SerialNumber>" + Escape(result.inputs.serial) + "</SerialNumber>";
  x += "<Status><InspectionStatusEnum>" + status + "</InspectionStatusEnum></Status></ActualComponent>"
       "</ActualComponentSet></ActualComponentSets>\n";
  x += "  </Results>\n</QIFDocument>\n";
  return x;
}

}  // namespace cadinspect
