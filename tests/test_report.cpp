// The report page and its drawings: generated from the data, self-contained, and drawn
// right (checked against independent counts).
#include <bit>
#include <fstream>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "proof/local_proof.hpp"
#include "report/html_page.hpp"
#include "report/json_figures.hpp"
#include "report/report_builder.hpp"
#include "report/report_page.hpp"
#include "report/rules_summary.hpp"
#include "report/run_directory.hpp"
#include "report/svg_cells.hpp"
#include "sim/runner/batch.hpp"

using namespace swarmform;
using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::proof;
using namespace swarmform::sim;
using namespace swarmform::report;
using nlohmann::json;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::source_path;
using swarmform::testing::temp_dir;

namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// Nothing on the page refers to anything outside it.
void expect_self_contained(const std::string& html) {
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  // The only absolute URL allowed is the SVG namespace name (an identifier, never fetched).
  std::string rest = html;
  for (std::size_t p; (p = rest.find("http://www.w3.org/2000/svg")) != std::string::npos;) rest.erase(p, 26);
  EXPECT_EQ(rest.find("http://"), std::string::npos);
  EXPECT_EQ(rest.find("https://"), std::string::npos);
}

// The JSON data block of a page.
json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"swarmform-data\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const auto b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::string pattern_report(const std::string& name, const std::string& variant = "baseline") {
  const Layout layout = Layout::moore();
  auto file = load_pattern_file(source_path("patterns/" + name + ".txt"), layout);
  RuleSet rules(layout, ActionSpace::for_layout(layout), file.pattern.desired_states(layout),
                Behaviour::from_preset(variant));
  PatternReportOptions o;
  o.pattern_file = name;
  return report_html(pattern_report_input(rules, file.pattern, o));
}

}  // namespace

TEST(ReportHtml, JsonForScriptCannotCloseTheScript) {
  const json j = {{"a", "</script><!-- <b>"}, {"n", 3}};
  const std::string s = json_for_script(j);
  EXPECT_EQ(s.find('<'), std::string::npos);
  EXPECT_EQ(json::parse(s), j);
}

TEST(ReportHtml, InlineSvgDropsTheProlog) {
  EXPECT_EQ(inline_svg("<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg x=\"1\"></svg>\n"), "<svg x=\"1\"></svg>\n");
  EXPECT_EQ(inline_svg("no figure"), "");
}

TEST(ReportSvg, StatePictureDrawsEveryNeighbourOfEveryMooreState) {
  const Layout moore = Layout::moore();
  for (State s = 1; s <= moore.full_mask(); ++s) {
    const auto svg = state_svg(moore, s);
    ASSERT_EQ(count_of(svg, "class=\"nb\""), static_cast<std::size_t>(std::popcount(s))) << s;
    ASSERT_EQ(count_of(svg, "class=\"self\""), 1u);
    ASSERT_EQ(count_of(svg, "<rect"), 9u);  // 8 sensed cells and the robot's own
  }
  // vonneumann senses 4 cells: 5 squares in the 3x3 picture.
  EXPECT_EQ(count_of(state_svg(Layout::von_neumann(), 0b1010), "<rect"), 5u);
  EXPECT_EQ(count_of(state_svg(Layout::von_neumann(), 0b1010), "class=\"nb\""), 2u);
}

TEST(ReportSvg, StatePictureHighlightsByLinkOrder) {
  // 162 = N, E, W (l1 = N is the most significant bit): N is drawn in the top middle cell.
  const Layout moore = Layout::moore();
  StateFigureOptions o;
  o.cell_px = 10;
  o.highlight = moore.bit(0);
  const auto svg = state_svg(moore, 162, o);
  EXPECT_EQ(count_of(svg, "#d2691e"), 1u);
  // The highlighted disc sits at the centre of the cell (x 1..2, y 0..1) of a 10 px grid.
  EXPECT_NE(svg.find("cx=\"16\" cy=\"6\" r=\"3.6\" fill=\"#d2691e\""), std::string::npos) << svg;
}

TEST(ReportSvg, CellsFigureAndAsciiRoundTrip) {
  const auto cells = cells_from_ascii({".#.", "###"});
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0], (Cell{1, 1}));
  EXPECT_EQ(Pattern(cells), Pattern({{1, 1}, {0, 0}, {1, 0}, {2, 0}}));
  const auto svg = cells_svg(cells, {});
  EXPECT_EQ(count_of(svg, "class=\"robot\""), 4u);
  EXPECT_NE(svg.find("x (East)"), std::string::npos);
  EXPECT_NE(svg.find("y (North)"), std::string::npos);
}

TEST(ReportFigures, DrawsStatesAndArrangementsWhateverTheShape) {
  const Layout moore = Layout::moore();
  FigureContext ctx;
  ctx.layout = &moore;
  // A state under a state key: a picture; the same number under another key: text.
  EXPECT_EQ(count_of(json_to_html("state", 162, ctx), "class=\"state\""), 1u);
  EXPECT_EQ(count_of(json_to_html("count", 162, ctx), "class=\"state\""), 0u);
  EXPECT_EQ(count_of(json_to_html("", {{"blocked_states", {3, 28, 96}}}, ctx), "class=\"state\""), 3u);
  // Arrangements as cells, as {"cells":..}, as ASCII rows, and as a multi-line string.
  const json list = json::array({json::array({json::array({0, 0}), json::array({1, 0})}),
                                 {{"cells", {{0, 0}, {0, 1}, {1, 1}}}},
                                 {{"ascii", {"##", "#."}}},
                                 "#.\n##"});
  const auto html = json_to_html("counter_examples", list, ctx);
  EXPECT_EQ(count_of(html, "class=\"cells\""), 4u);
  EXPECT_EQ(count_of(html, "data-robots=\"3\""), 3u);
  // More items than max_items: the rest are counted, not dropped silently.
  ctx.max_items = 2;
  EXPECT_NE(json_to_html("counter_examples", list, ctx).find("and 2 more"), std::string::npos);
}

TEST(ReportPage, PatternReportFollowsThePattern) {
  // Hand-checked desired sets (docs/method.md §2): the page draws exactly these states.
  const std::vector<State> t4{3, 28, 96, 162}, hex{9, 20, 65, 72, 132, 144};
  const auto a = pattern_report("triangle4"), b = pattern_report("hexagon");
  for (auto& [html, desired] : {std::pair{a, t4}, std::pair{b, hex}}) {
    expect_self_contained(html);
    const auto pos = html.find("id=\"desired-states\"");
    ASSERT_NE(pos, std::string::npos);
    const auto section = html.substr(pos, html.find("</section>", pos) - pos);
    EXPECT_EQ(count_of(section, "class=\"state\""), desired.size());
    for (State s : desired) EXPECT_NE(section.find("data-state=\"" + std::to_string(s) + "\""), std::string::npos);
    const json data = page_data(html);
    EXPECT_EQ(data["rules"]["desired"].get<std::vector<State>>(), desired);
  }
  EXPECT_NE(a, b);
  // Another behaviour on the same pattern changes the counts on the page.
  const auto c = pattern_report("triangle4", "alt2");
  EXPECT_NE(page_data(a)["rules"]["counts"], page_data(c)["rules"]["counts"]);
}

TEST(ReportPage, CountsOnThePageAreTheRuleSetsCounts) {
  const auto html = pattern_report("triangle9");
  const Layout moore = Layout::moore();
  auto file = load_pattern_file(source_path("patterns/triangle9.txt"), moore);
  RuleSet rules(moore, ActionSpace::for_layout(moore), file.pattern.desired_states(moore), Behaviour{});
  // Independent count: classify every state here.
  std::size_t blocked = 0, active = 0;
  for (State s = 1; s <= moore.full_mask(); ++s) {
    if (rules.is_desired(s)) continue;
    (rules.actions_of(s) ? active : blocked)++;
  }
  EXPECT_NE(html.find("<tr data-count=\"blocked\"><td>blocked (no safe action)</td><td class=\"num\">" +
                      std::to_string(blocked) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr data-count=\"active\"><td>active</td><td class=\"num\">" + std::to_string(active) + "</td>"),
            std::string::npos);
  const auto bpos = html.find("id=\"blocked-states\"");
  EXPECT_EQ(count_of(html.substr(bpos, html.find("</div>\n<details", bpos) - bpos), "class=\"state\""), blocked);
}

TEST(ReportPage, MissingProducersAreSaidPlainly) {
  ReportInput in;
  in.title = "t";
  in.rules.unavailable = "rule summary missing";
  in.proof.unavailable = "proof checker not available in this build";
  in.unique.unavailable = "uniqueness search not available in this build";
  const auto html = report_html(in);
  EXPECT_NE(html.find("proof checker not available in this build"), std::string::npos);
  EXPECT_NE(html.find("uniqueness search not available in this build"), std::string::npos);
  EXPECT_EQ(html.find("id=\"proof-table\""), std::string::npos);
}

TEST(ReportPage, ProofDocumentDrawsEachConditionAndWitness) {
  ReportInput in;
  in.title = "t";
  in.rules.data = {{"layout", "moore"}};
  in.proof.data = {{"conclusion", "not proven"},
                   {"conditions",
                    {{{"name", "lemma1"}, {"holds", true}},
                     {{"name", "lemma2.1"}, {"status", "not needed"}},
                     {{"name", "theorem4"}, {"holds", false}, {"witness", {{"from", 162}, {"to", 163}}}}}}};
  const auto html = report_html(in);
  EXPECT_NE(html.find("data-conditions=\"3\""), std::string::npos);
  EXPECT_NE(html.find("data-condition=\"theorem4\" data-status=\"fails\""), std::string::npos);
  EXPECT_NE(html.find("data-condition=\"lemma1\" data-status=\"holds\""), std::string::npos);
  EXPECT_NE(html.find("data-condition=\"lemma2.1\" data-status=\"not needed\""), std::string::npos);
  EXPECT_NE(html.find("data-state=\"162\""), std::string::npos);
  EXPECT_NE(html.find("data-state=\"163\""), std::string::npos);
  EXPECT_NE(html.find("not proven"), std::string::npos);
}

TEST(ReportPage, RunDirectoryOfAFakeBatch) {
  const auto dir = temp_dir("report-run");
  BatchSpec spec;
  spec.out_dir = dir;
  spec.command = "grid";
  spec.configuration = {{"pattern", {".#.", "###"}}, {"variant", "baseline"}};
  spec.master_seed = 5;
  spec.trials = 12;
  spec.quiet = true;
  spec.columns = {"start"};
  // Even trials form after 10*i steps, odd ones are stuck.
  spec.run_trial = [](std::size_t i, std::uint64_t) {
    return TrialResult{i % 2 ? "stuck" : "formed", 10.0 * static_cast<double>(i), {"(0,0);(1,0)"}};
  };
  const auto summary = run_batch(spec);
  ASSERT_EQ(summary.outcomes.at("formed"), 6u);
  {
    std::ofstream svg(dir / "steps.svg");
    svg << "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"><text>MARKER-HISTOGRAM</text></svg>\n";
  }
  const auto html = report_html(run_report_input(dir));
  expect_self_contained(html);
  EXPECT_NE(html.find("<tr data-outcome=\"formed\"><td>formed</td><td class=\"num\">6</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr data-outcome=\"stuck\"><td>stuck</td><td class=\"num\">6</td>"), std::string::npos);
  EXPECT_NE(html.find("MARKER-HISTOGRAM"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  // Formed measures 0, 20, ..., 100: median 50, max 100.
  const auto row = html.find("<tr data-row=\"formed\">");
  ASSERT_NE(row, std::string::npos);
  const auto formed_row = html.substr(row, html.find("</tr>", row) - row);
  EXPECT_NE(formed_row.find("<td class=\"num\">50</td>"), std::string::npos) << formed_row;
  EXPECT_NE(formed_row.find("<td class=\"num\">100</td>"), std::string::npos) << formed_row;
  // Every trial is a row of the trial table (plus the header row).
  const auto t = html.find("id=\"trials\"");
  EXPECT_EQ(count_of(html.substr(t, html.find("</table>", t) - t), "<tr>"), 13u);
  // The pattern of the configuration is drawn.
  EXPECT_NE(html.find("data-robots=\"4\""), std::string::npos);
  // A pattern report with the run added: both on one page, the run's tables once.
  const auto r = run_cli("report triangle4 --run " + dir.string() + " --out " + (dir / "both.html").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto both = slurp(dir / "both.html");
  EXPECT_NE(both.find("id=\"desired-states\""), std::string::npos);
  EXPECT_EQ(count_of(both, "<table id=\"outcomes\">"), 1u);
  EXPECT_NE(both.find("MARKER-HISTOGRAM"), std::string::npos);
  EXPECT_EQ(run_cli("report triangle4 --run /nonexistent --out " + (dir / "x.html").string()).exit_code, 2);
  // Without steps.svg the report draws a histogram from trials.csv itself.
  std::filesystem::remove(dir / "steps.svg");
  const auto html2 = report_html(run_report_input(dir));
  EXPECT_NE(html2.find("data-file=\"report-histogram\""), std::string::npos);
  EXPECT_NE(html2.find("6 of 12 trials formed"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ReportCli, WritesThePageAndRejectsBadInput) {
  const auto dir = temp_dir("report-cli");
  const auto out = (dir / "r.html").string();
  auto r = run_cli("report triangle4 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The path first, then where the results differ from the paper (the paper's triangle4 is
  // not proven by the literal local conditions).
  EXPECT_EQ(r.out.substr(0, out.size() + 1), out + "\n");
  EXPECT_NE(r.out.find("\npaper      differs from the paper: triangle4 baseline/alt1"), std::string::npos) << r.out;
  const auto html = slurp(out);
  expect_self_contained(html);
  EXPECT_NE(html.find("data-state=\"162\""), std::string::npos);

  EXPECT_EQ(run_cli("report no-such-pattern.txt --out " + out).exit_code, 2);
  EXPECT_EQ(run_cli("report " + dir.string() + " --out " + out).exit_code, 2);  // a directory without manifest
  std::ofstream(dir / "bad.json") << "{not json";
  r = run_cli("report triangle4 --proof-json " + (dir / "bad.json").string() + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos);
  // A proof document given on the command line is drawn.
  std::ofstream(dir / "proof.json") << R"({"conditions":[{"name":"lemma1","holds":false,"witness":{"state":12}}]})";
  ASSERT_EQ(run_cli("report triangle4 --proof-json " + (dir / "proof.json").string() + " --out " + out).exit_code, 0);
  EXPECT_NE(slurp(out).find("data-condition=\"lemma1\" data-status=\"fails\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A report whose uniqueness count takes seconds (triangle25 under alt3: the count by rows, about
// 12 s on one thread) says so on stderr, as `unique` does; -q silences it.
TEST(ReportCli, ShowsTheUniquenessCountsProgressUnlessQuiet) {
  const auto dir = temp_dir("report-progress");
  const auto out = (dir / "r.html").string();
  auto r = run_cli("report triangle25 --variant alt3 --skip proof --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("unique: rows: strips:"), std::string::npos) << r.err;
  r = run_cli("report triangle9 --variant alt4 --skip proof -q --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(ReportPage, ProofTableHoldsEveryConditionOfTheProofChecker) {
  const Layout moore = Layout::moore();
  auto file = load_pattern_file(source_path("patterns/triangle9.txt"), moore);
  for (const char* variant : {"baseline", "alt3"}) {
    RuleSet rules(moore, ActionSpace::for_layout(moore), file.pattern.desired_states(moore), Behaviour::from_preset(variant));
    const auto report = proof::prove(rules);
    const auto html = pattern_report("triangle9", variant);
    EXPECT_NE(html.find(fmt::format("data-conditions=\"{}\"", report.conditions.size())), std::string::npos);
    for (const auto& c : report.conditions)
      EXPECT_NE(html.find(fmt::format("data-condition=\"{}\" data-status=\"{}\"", c.id, proof::to_string(c.verdict))),
                std::string::npos)
          << variant << " " << c.id;
    EXPECT_EQ(page_data(html)["proof"]["proven"], report.proven);
  }
}
