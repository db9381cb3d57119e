// The plugin's view of its host (plugin/src/host.cpp): what set_host keeps from the
// host table, how a shorter (older) table is read only up to its struct_size, and where
// log lines go with and without a host.
#include <gtest/gtest.h>

#include <cstddef>

#include "faceover/colour/colour.h"
#include "instance.h"
#include "plugin_harness.h"

using namespace faceover::plugin;

TEST(PluginHost, KeepsTheHostsConfigWorkingSpaceAndLogUntilForgotten) {
  faceover::test::LogSink sink;
  const VspHostApi host = faceover::test::host_api(sink, "host_test", "/studio/config.ocio", "ACEScg");
  set_host(&host);
  EXPECT_EQ(host_ocio_config(), "/studio/config.ocio");
  EXPECT_EQ(host_working_space(), "ACEScg");
  host_log(VSP_LOG_WARNING, "to the host");
  EXPECT_EQ(sink.count("to the host"), 1u);
  set_host(nullptr);
  EXPECT_EQ(host_ocio_config(), faceover::colour::kDefaultConfigUri);
  EXPECT_EQ(host_working_space(), "");
  host_log(VSP_LOG_WARNING, "to stderr");  // no host: nothing reaches the old sink
  EXPECT_EQ(sink.count("to stderr"), 0u);
}

TEST(PluginHost, AnEmptyConfigMeansTheEmbeddedDefault) {
  faceover::test::LogSink sink;
  const VspHostApi host = faceover::test::host_api(sink, "host_test", "", "lin_rec709");
  set_host(&host);
  EXPECT_EQ(host_ocio_config(), faceover::colour::kDefaultConfigUri);
  EXPECT_EQ(host_working_space(), "lin_rec709");
  set_host(nullptr);
}

TEST(PluginHost, AShortHostTableIsReadOnlyUpToItsSize) {
  faceover::test::LogSink sink;
  VspHostApi host = faceover::test::host_api(sink, "host_test", "/studio/config.ocio", "ACEScg");
  host.struct_size = offsetof(VspHostApi, ocio_config);  // a table that ends before the colour fields
  set_host(&host);
  EXPECT_EQ(host_ocio_config(), faceover::colour::kDefaultConfigUri) << "read past the table's size";
  EXPECT_EQ(host_working_space(), "");
  set_host(nullptr);
}
