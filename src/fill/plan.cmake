# The plan file of `scanmend serve` and `scanmend fill --plan` (issue 5): HoleChoice ⇄ JSON.
# Needs nlohmann_json, which the fill pipeline already links.
set(SCANMEND_FILL_PLAN_SOURCES fill/fill_plan_json.cpp)
