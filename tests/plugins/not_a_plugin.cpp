// A shared object that registers nothing and has no shadelab_plugin_abi.
extern "C" int shadelab_test_not_a_plugin() { return 42; }
