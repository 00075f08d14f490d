// The page's messages, parsed strictly (docs/serve.md): each kind, and what is refused.
#include <gtest/gtest.h>

#include <string>

#include "iad/web/message.hpp"

using iad::web::parse_client_message;

TEST(WebMessage, ParsesTheFourKinds) {
  const auto f = parse_client_message(R"({"type":"force","value":[1.5,-2,3e1,0]})");
  ASSERT_TRUE(f) << f.error().message;
  const auto& force = std::get<iad::web::ForceMessage>(*f);
  EXPECT_EQ(force.value[0], 1.5);
  EXPECT_EQ(force.value[1], -2.0);
  EXPECT_EQ(force.value[2], 30.0);
  const auto s = parse_client_message(R"( {"key":"admittance_mass", "type":"set",
      "value":[36,36,36,3.6]} )");
  ASSERT_TRUE(s) << s.error().message;
  const auto& set = std::get<iad::web::SetMessage>(*s);
  EXPECT_EQ(set.key, "admittance_mass");
  EXPECT_EQ(std::get<std::vector<double>>(set.value).at(3), 3.6);
  const auto b = parse_client_message(R"({"type":"set","key":"virtual_limits","value":false})");
  ASSERT_TRUE(b);
  EXPECT_FALSE(std::get<bool>(std::get<iad::web::SetMessage>(*b).value));
  const auto n = parse_client_message(R"({"type":"set","key":"controller","value":"p\u0069d"})");
  ASSERT_TRUE(n);
  EXPECT_EQ(std::get<std::string>(std::get<iad::web::SetMessage>(*n).value), "pid");
  const auto flt = parse_client_message(R"({"type":"fault","spec":"nan@0:0.5"})");
  ASSERT_TRUE(flt);
  EXPECT_EQ(std::get<iad::web::FaultMessage>(*flt).spec, "nan@0:0.5");
  EXPECT_TRUE(parse_client_message(R"({"type":"reset_faults"})"));
}

TEST(WebMessage, RefusesWhatIsMalformedOrUnknown) {
  for (const char* bad : {
           "",
           "null",
           "[1,2]",
           "{",
           R"({"type":"force"})",
           R"({"type":"force","value":[1,2,3]})",
           R"({"type":"force","value":[1,2,3,"4"]})",
           R"({"type":"force","value":[1,2,3,1e999]})",
           R"({"type":"force","value":[1,2,3,NaN]})",
           R"({"type":"force","value":[1,2,3,4],"extra":1})",
           R"({"type":"force","type":"force","value":[1,2,3,4]})",
           R"({"type":"force","value":[01,2,3,4]})",
           R"({"type":"force","value":[1,2,3,4]} x)",
           R"({"type":"teleport"})",
           R"({"type":"set","key":"payload"})",
           R"({"type":"set","key":3,"value":1})",
           R"({"type":"set","key":"payload","value":{"kg":3}})",
           R"({"type":"fault","spec":7})",
           R"({"type":"reset_faults","now":true})",
           R"({"type":"fault","spec":"a\u00e9"})",
           "{\"type\":\"fault\",\"spec\":\"a\nb\"}",
           R"({"type":"set","key":"x","value":[[[[[[1]]]]]]})",
       }) {
    EXPECT_FALSE(parse_client_message(bad)) << bad;
  }
  std::string big = R"({"type":"fault","spec":")" + std::string(5000, 'a') + "\"}";
  const auto r = parse_client_message(big);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("at most 4096"), std::string::npos) << r.error().message;
}
