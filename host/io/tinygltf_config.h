#pragma once
// tinygltf as sigcl uses it: no images, so no stb_image. Every file that includes tinygltf goes
// through this header, so the inline parts agree with the implementation in host/io/gltf.cpp.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
