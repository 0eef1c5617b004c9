scanmend_add_test(fill_donor_test SOURCES fill/donor_test.cpp DEPENDS scanmend_fill)
