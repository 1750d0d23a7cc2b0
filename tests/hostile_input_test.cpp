// Inputs written to hurt: each gets one error (or is inert), quickly, never a crash or hours
// of work. docs/reliability.md lists them.
#include <catch2/catch.hpp>

#include <string>

#include "blockflow/diagram.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string load_error(const std::string& text) {
  return diagram_error([&] { load_diagram_text(text, "hostile.xml"); });
}

}  // namespace

TEST_CASE("absurd sizes are refused with a reason", "[hostile]") {
  CHECK(compile_error(diagram(R"(<block type="Clock" name="c"/>
    <block type="Demux" name="d" outputs="100000"/><connect from="c" to="d"/>)")) ==
        "test.xml:4: error: block 'd' (Demux): more than 65536 outputs");
  CHECK(compile_error(diagram(R"(<block type="Mux" name="m" inputs="1e12"/>)")) ==
        "test.xml:3: error: block 'm' (Mux): inputs must be a whole number >= 1");
}

TEST_CASE("a run of more than 1e9 steps needs --force", "[hostile]") {
  const std::string d = diagram(R"(<block type="Clock" name="c"/><log signal="c"/>)",
                                R"(<simulation stop="1e12" step="1e-3"/>)");
  CHECK(compile_error(d) ==
        "test.xml:2: error: the run would take about 1e+15 major steps (more than 1e9); "
        "shorten it, or pass --force");
  CompileOptions forced;
  forced.force = true;
  CHECK_NOTHROW(compile_text(d, forced));
  // A fast discrete rate counts as much as a small solver step.
  CHECK_THAT(compile_error(diagram(R"(<block type="Clock" name="c"/>
    <block type="UnitDelay" name="z" sample_time="1e-12"/><connect from="c" to="z"/>)",
                                   R"(<simulation stop="10" solver="dopri5"/>)")),
             Catch::Contains("1e+13 major steps"));
}

TEST_CASE("start and stop times must be finite", "[hostile]") {
  CHECK(
      compile_error(diagram(R"(<block type="Clock" name="c"/>)", R"(<simulation stop="0/0"/>)")) ==
      "test.xml:2: error: simulation stop: '0/0' is not a finite number");
  CHECK(compile_error(
            diagram(R"(<block type="Clock" name="c"/>)", R"(<simulation start="-1/0"/>)")) ==
        "test.xml:2: error: simulation start: '-1/0' is not a finite number");
}

TEST_CASE("entities are never expanded: billion laughs and external entities are inert",
          "[hostile]") {
  std::string laughs = "<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n<!ENTITY lol \"lol\">\n";
  for (int i = 1; i <= 9; ++i) {
    laughs += "<!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k)
      laughs += "&lol" + (i == 1 ? std::string() : std::to_string(i - 1)) + ";";
    laughs += "\">\n";
  }
  laughs += "]>\n<diagram name=\"&lol9;\" format=\"1\"/>\n";
  // Either refused or loaded with the reference left as written: never 10^9 "lol"s.
  try {
    const DiagramDefinition d = load_diagram_text(laughs, "laughs.xml");
    CHECK(d.name.size() < 16);
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()).rfind("laughs.xml:", 0) == 0);
  }

  const std::string external = R"(<?xml version="1.0"?>
<!DOCTYPE d [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<diagram name="x" format="1"><parameters><parameter name="p" value="&secret;"/></parameters>
</diagram>)";
  try {
    const DiagramDefinition d = load_diagram_text(external, "xxe.xml");
    REQUIRE(d.parameters.size() == 1);
    CHECK(d.parameters[0].expression.find("root") == std::string::npos);
  } catch (const DiagramError& e) {
    CHECK(std::string(e.what()).rfind("xxe.xml:", 0) == 0);
  }
}

TEST_CASE("deep nesting and huge files are refused, not a stack overflow", "[hostile]") {
  std::string deep = "<diagram name=\"d\">";
  for (int i = 0; i < 100000; ++i) deep += "<subsystem name=\"s\">";
  CHECK_THAT(load_error(deep), Catch::StartsWith("hostile.xml:"));

  const std::string huge = "<diagram name=\"d\">" + std::string(65 << 20, ' ') + "</diagram>";
  CHECK(load_error(huge) == "hostile.xml: error: the diagram is larger than 64 MiB");
}
