# Candidate patches from other scans (issue 6): the input and its donors merged for selection.
set(SCANMEND_FILL_DONOR_SOURCES fill/donors.cpp)
