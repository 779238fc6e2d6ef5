tacit_add_test(test_inproc SOURCES test_inproc.cpp LIBS tacit_transport)
