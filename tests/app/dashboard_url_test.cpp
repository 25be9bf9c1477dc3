// The dashboard URLs g2u serve prints and opens (app/dashboard_url.hpp).
#include "app/dashboard_url.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace g2u::app {
namespace {

TEST(DashboardUrl, LoopbackWildcardAndIpv6) {
  EXPECT_EQ(dashboard_url("127.0.0.1", 8080, ""), "http://127.0.0.1:8080/");
  EXPECT_EQ(dashboard_url("0.0.0.0", 8080, "ab12"), "http://127.0.0.1:8080/?token=ab12");
  EXPECT_EQ(dashboard_url("", 80, ""), "http://127.0.0.1:80/");
  EXPECT_EQ(dashboard_url("::1", 9000, ""), "http://[::1]:9000/");
  EXPECT_EQ(dashboard_url("192.168.1.20", 8080, "t"), "http://192.168.1.20:8080/?token=t");
}

TEST(DashboardUrl, NetworkUrlsOnlyOffLoopback) {
  const std::vector<std::string> lan = {"192.168.1.20", "10.0.0.5"};
  EXPECT_TRUE(network_urls("127.0.0.1", 8080, "", lan).empty());
  EXPECT_TRUE(network_urls("localhost", 8080, "", lan).empty());
  EXPECT_EQ(network_urls("0.0.0.0", 8080, "t", lan),
            (std::vector<std::string>{"http://192.168.1.20:8080/?token=t", "http://10.0.0.5:8080/?token=t"}));
  EXPECT_EQ(network_urls("10.0.0.5", 8080, "t", lan),
            (std::vector<std::string>{"http://10.0.0.5:8080/?token=t"}));
  EXPECT_TRUE(network_urls("0.0.0.0", 8080, "t", {}).empty());
}

TEST(DashboardUrl, LanAddressesAreDottedIpv4WithoutLoopback) {
  for (const std::string& a : lan_addresses()) {
    EXPECT_NE(a.rfind("127.", 0), 0u) << a;
    EXPECT_EQ(std::count(a.begin(), a.end(), '.'), 3) << a;
  }
}

TEST(DashboardUrl, MissingOpenerIsSaid) {
  EXPECT_EQ(open_in_browser("http://127.0.0.1:1/", "g2u-no-such-opener"),
            "g2u-no-such-opener is not installed (Debian: xdg-utils)");
}

}  // namespace
}  // namespace g2u::app
