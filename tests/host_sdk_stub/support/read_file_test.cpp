#include "faceover/support/read_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "faceover/support/atomic_file.h"

namespace fs = std::filesystem;

TEST(ReadFileBytes, ReturnsEveryByteIncludingNulsAndWhatWriteFileAtomicWrote) {
  const fs::path dir = fs::temp_directory_path() / ("faceover_read_file_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bytes("glTF\0\x02\xff\n tail", 12);
  faceover::write_file_atomic(dir / "f.bin", bytes);
  const auto read = faceover::read_file_bytes(dir / "f.bin");
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(*read, bytes);
  faceover::write_file_atomic(dir / "empty", "");
  EXPECT_EQ(faceover::read_file_bytes(dir / "empty"), std::optional<std::string>(""));
  fs::remove_all(dir);
}

TEST(ReadFileBytes, AMissingFileIsNullopt) {
  EXPECT_FALSE(faceover::read_file_bytes("/nonexistent/faceover/file").has_value());
}
