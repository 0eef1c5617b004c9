# Principal curvatures by normal voting (§5.2.1). Owned separately from the rest of the select
# module; src/select/sources.cmake appends these sources to scanmend_select (paths relative to
# src/) and must depend on scanmend_spatial.
set(SCANMEND_SELECT_CURVATURE_SOURCES select/principal_curvatures.cpp)
