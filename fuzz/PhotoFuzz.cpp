// fuzz_photo: the background photo reader (PNG through libpng, JPEG through libjpeg,
// both behind setjmp) straight from memory. Any input must give a clean one-line error
// naming the file, or a photo whose pixels fill its size: no crash, no sanitizer report,
// no allocation beyond what the input can fill.
#include <cstddef>
#include <cstdint>
#include <span>

#include "lucent/core/Check.h"
#include "lucent/io/PhotoFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    auto photo = lucent::io::DecodePhoto(std::as_bytes(std::span(data, size)), "fuzz.jpg");
    if (photo) {
        LUCENT_CHECK(photo->width > 0 && photo->height > 0);
        LUCENT_CHECK(photo->rgb.size() == std::size_t(photo->width) * std::size_t(photo->height) * 3);
    } else {
        LUCENT_CHECK(photo.error().starts_with("fuzz.jpg: "));
        LUCENT_CHECK(photo.error().find('\n') == std::string::npos);
    }
    return 0;
}
