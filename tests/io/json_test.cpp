#include "iad/io/json.hpp"

#include <gtest/gtest.h>

namespace {

TEST(JsonTree, NestsDottedKeysAndWritesStringArrays) {
  iad::io::JsonTree t;
  t.set("x.mass", 507.0);
  t.set("x.ok", true);
  t.set("x.warnings", iad::io::JsonStrings{"a \"quoted\" word", "two"});
  t.set("y.warnings", iad::io::JsonStrings{});
  EXPECT_EQ(t.dump(),
            "{\n  \"x\": {\n    \"mass\": 507,\n    \"ok\": true,\n    \"warnings\": [\"a "
            "\\\"quoted\\\" word\", \"two\"]\n  },\n  \"y\": {\n    \"warnings\": []\n  }\n}\n");
}

}  // namespace
