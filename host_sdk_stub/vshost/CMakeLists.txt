# vshost — the stub virtual-studio host CLI (docs/vshost.md).
faceover_executable(vshost SOURCES src/main.cpp LIBS faceover::host)
