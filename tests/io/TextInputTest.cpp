// Reading text from outside (io/TextInput.h) and what Document makes of text that is not
// well-formed XML: every refusal with its line and words a user can act on.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "sinew/io/Document.h"
#include "sinew/io/TextInput.h"

namespace fs = std::filesystem;
using sinew::io::Document;
using sinew::io::LoadError;

namespace {

fs::path tempDir() {
    fs::path dir = fs::temp_directory_path() / ("sinew-textinput-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

sinew::io::TextProblem problemOf(const std::string& text) {
    sinew::io::TextProblem p;
    EXPECT_TRUE(sinew::io::findTextProblem(text, p)) << "no problem found in: " << text;
    return p;
}

LoadError loadError(const std::string& text) {
    Document d;
    LoadError e;
    EXPECT_FALSE(d.loadString(text, "t.nmcb", &e)) << text;
    return e;
}

}  // namespace

TEST(TextInput, ValidUtf8IsAccepted) {
    sinew::io::TextProblem p;
    EXPECT_FALSE(sinew::io::findTextProblem("plain ascii\n\ttab\r\n", p));
    EXPECT_FALSE(
        sinew::io::findTextProblem("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x92\xAA", p));  // é € 💪
    EXPECT_FALSE(sinew::io::findTextProblem("\xEF\xBB\xBF<a/>", p));  // UTF-8 byte-order mark
}

TEST(TextInput, InvalidUtf8IsFoundWithItsLineAndColumn) {
    const auto latin1 = problemOf("<a>\n  <b Name=\"caf\xE9\"/>\n</a>");
    EXPECT_EQ(latin1.line, 2);
    EXPECT_EQ(latin1.column, 15);
    EXPECT_NE(latin1.message.find("not valid UTF-8 (byte 0xE9 at column 15)"), std::string::npos)
        << latin1.message;
    // Overlong forms, surrogates, code points above U+10FFFF and truncated sequences.
    for (const char* bad : {"\xC0\xAF", "\xE0\x80\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80",
                            "\xF5\x80\x80\x80", "\xE2\x82", "\x80", "\xFF"})
        EXPECT_FALSE(sinew::io::isValidUtf8(bad)) << bad;
}

TEST(TextInput, NulControlCharactersAndUtf16AreRefused) {
    EXPECT_NE(problemOf(std::string("<a>\0</a>", 8)).message.find("NUL"), std::string::npos);
    const auto ctrl = problemOf("<a>\x01</a>");
    EXPECT_NE(ctrl.message.find("control character 0x01"), std::string::npos) << ctrl.message;
    EXPECT_NE(problemOf(std::string("\xFF\xFE<\0a\0", 6)).message.find("UTF-16"),
              std::string::npos);
    EXPECT_NE(problemOf(std::string("\xFE\xFF\0<\0a", 6)).message.find("UTF-16"),
              std::string::npos);
}

TEST(TextInput, DevZeroIsRefusedAtOnce) {
    std::string text, error;
    int line = -1;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(sinew::io::readTextFile("/dev/zero", text, &error, &line));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
    EXPECT_NE(error.find("NUL"), std::string::npos) << error;
    EXPECT_EQ(line, 1);
    EXPECT_TRUE(text.empty());
}

TEST(TextInput, TheSizeLimitCountsWhatIsReadNotWhatTheFileClaims) {
    // A pipe claims size 0; the limit still holds.
    // The reader stops early, so the writer's next write fails with EPIPE: ignore SIGPIPE
    // meanwhile, or it would end the test program.
    struct sigaction ignore {
    }, previous{};
    ignore.sa_handler = SIG_IGN;
    ASSERT_EQ(::sigaction(SIGPIPE, &ignore, &previous), 0);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    std::thread writer([w = fds[1]] {
        const std::string chunk(4096, 'x');
        for (int i = 0; i < 64; ++i)
            if (::write(w, chunk.data(), chunk.size()) < 0) break;
        ::close(w);
    });
    std::string text, error;
    const bool ok = sinew::io::readTextFile("/dev/fd/" + std::to_string(fds[0]), text, &error,
                                            nullptr, /*maxBytes=*/100000);
    ::close(fds[0]);
    writer.join();
    ::sigaction(SIGPIPE, &previous, nullptr);
    EXPECT_FALSE(ok);
    EXPECT_NE(error.find("larger than"), std::string::npos) << error;
    // A regular file over the limit is refused from its size, before reading.
    const fs::path big = tempDir() / "big.nmcb";
    { std::ofstream(big) << std::string(200000, 'y'); }
    EXPECT_FALSE(sinew::io::readTextFile(big.string(), text, &error, nullptr, 100000));
    EXPECT_NE(error.find("larger than"), std::string::npos) << error;
    EXPECT_TRUE(sinew::io::readTextFile(big.string(), text, &error, nullptr, 300000)) << error;
    EXPECT_EQ(text.size(), 200000u);
}

TEST(TextInput, AFifoNobodyWritesToIsGivenUpOn) {
    const fs::path fifo = tempDir() / "fifo";
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string text, error;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(sinew::io::readTextFile(fifo.string(), text, &error, nullptr,
                                         sinew::io::kMaxTextFileBytes, /*idleSeconds=*/1));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
    EXPECT_NE(error.find("nothing arrived"), std::string::npos) << error;
    // A writer that comes a little later is waited for.
    std::thread writer([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        std::ofstream(fifo) << "<NeuromechanicFile/>";
    });
    EXPECT_TRUE(sinew::io::readTextFile(fifo.string(), text, &error, nullptr,
                                        sinew::io::kMaxTextFileBytes, 5))
        << error;
    writer.join();
    EXPECT_EQ(text, "<NeuromechanicFile/>");
}

TEST(TextInput, DirectoriesAndMissingFilesAreRefused) {
    std::string text, error;
    EXPECT_FALSE(sinew::io::readTextFile(tempDir().string(), text, &error));
    EXPECT_NE(error.find("directory"), std::string::npos) << error;
    EXPECT_FALSE(sinew::io::readTextFile((tempDir() / "missing.nmcb").string(), text, &error));
    EXPECT_NE(error.find("cannot open file"), std::string::npos) << error;
}

TEST(DocumentLoad, TextThatIsNotUtf8IsRefusedWithItsLine) {
    const LoadError e = loadError(
        "<NeuromechanicFile>\n<Bodies>\n<RigidBody Name=\"caf\xE9\"/>\n"
        "</Bodies>\n</NeuromechanicFile>");
    EXPECT_EQ(e.line, 3);
    EXPECT_NE(e.message.find("not valid UTF-8"), std::string::npos) << e.message;
    // The declaration explains where the bytes came from.
    const LoadError declared = loadError(
        "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
        "<NeuromechanicFile Name=\"\xE9\"/>");
    EXPECT_NE(declared.message.find("declares encoding=\"ISO-8859-1\""), std::string::npos)
        << declared.message;
}

TEST(DocumentLoad, CharacterReferencesToNonCharactersAreRefused) {
    // tinyxml2 decodes &#xD800; to bytes that are not UTF-8, &#0; to the end of the string.
    for (const char* ref :
         {"&#xD800;", "&#1;", "&#0;", "&#xFFFE;", "&#x110000;", "&#99999999999;"}) {
        const LoadError e =
            loadError(std::string("<NeuromechanicFile>\n<Bodies>\n<RigidBody Name=\"a") + ref +
                      "\"/>\n</Bodies>\n</NeuromechanicFile>");
        // Columns count from 1, as editors do: the '&' is the 19th character of line 3.
        EXPECT_EQ(e.line, 3) << ref;
        EXPECT_NE(e.message.find(std::string("the character reference ") + ref + " at column 19"),
                  std::string::npos)
            << e.message;
    }
    // Ordinary references are fine, and comments and CDATA hold no references.
    Document d;
    LoadError e;
    EXPECT_TRUE(
        d.loadString("<NeuromechanicFile Name=\"&#xE9;&#233;&amp;&lt;\">"
                     "<!-- &#0; --><![CDATA[&#1;]]></NeuromechanicFile>",
                     "t", &e))
        << e.message;
    // Nor do declarations, DOCTYPEs, comments and attribute values hold tags to count.
    EXPECT_TRUE(
        d.loadString("<?xml version=\"1.0\"?>\n<!DOCTYPE NeuromechanicFile>\n"
                     "<!-- </a> -->\n<NeuromechanicFile Name='x/>y' Other=\"a>b\">\n"
                     "<Bodies/><![CDATA[</c>]]></NeuromechanicFile>\n<!-- end -->\n",
                     "t", &e))
        << e.message;
}

TEST(DocumentLoad, XmlErrorsAreInTheUsersWords) {
    struct Case {
        const char* text;
        int line;
        const char* words;
    };
    const Case cases[] = {
        {"<NeuromechanicFile>\n<Mass>2</mass>\n</NeuromechanicFile>", 2,
         "an end tag does not match the open element <Mass>"},
        {"<NeuromechanicFile>\n<Mass x=1>2</Mass>\n</NeuromechanicFile>", 2,
         "an attribute of <Mass> is malformed"},
        {"<NeuromechanicFile>\n<Mass\n</NeuromechanicFile>", 2, "a tag is malformed"},
        {"<NeuromechanicFile>\n<!-- unclosed\n</NeuromechanicFile>", 2,
         "a comment <!-- is not closed"},
        // The line of the innermost element left open, where its end tag is missing.
        {"<NeuromechanicFile>\n<Bodies>\n", 2, "the file ends before every element is closed"},
        {"<NeuromechanicFile>\n<Bodies>\n<RigidBody>\n\n", 3,
         "the element that starts on this line"},
        {"<NeuromechanicFile/>\ntrailing words", 2, "text outside the root element"},
        {"", 0, "the file is empty"},
        {"<NeuromechanicFile/>\n<Second/>", 2, "a second top-level element <Second>"},
        // tinyxml2 stops at an end tag with no element open and drops the rest, silently.
        {"<NeuromechanicFile/>\n</Extra>\n<More/>", 2,
         "the end tag </Extra> closes no open element; everything after it would be lost"},
        {"words</B>\n<NeuromechanicFile/>", 1, "the end tag </B> closes no open element"},
        {"stray words\n<NeuromechanicFile/>", 1, "text outside the root element"},
    };
    for (const Case& c : cases) {
        const LoadError e = loadError(c.text);
        EXPECT_EQ(e.message.rfind("malformed XML: ", 0), 0u) << e.message;
        EXPECT_NE(e.message.find(c.words), std::string::npos) << c.text << "\n -> " << e.message;
        EXPECT_EQ(e.message.find("ErrorID"), std::string::npos) << e.message;
        if (c.line) {
            EXPECT_EQ(e.line, c.line) << c.text << "\n -> " << e.message;
        }
    }
}
