#!/usr/bin/env python3
"""The DDS-Security permission table agrees in its three places: every topic of
common/dds/topics.hpp is in deploy/security/make-keystore.sh, and the script's publish/subscribe
grants are exactly the role x topic table of docs/security.md."""
import re
import sys


def topics_hpp(path):
    return set(re.findall(r'constexpr const char\* k\w+ = "(delta/[^"]+)"', open(path).read()))


def keystore_grants(path):
    text = open(path).read()
    var = dict(re.findall(r'\b([A-Z][A-Z_]*)=(delta/[\w/]+)', text))
    all_topics = {var[v] for v in re.findall(r'\$(\w+)', re.search(r'all_topics="([^"]*)"', text).group(1))}
    grants = {}
    for kind, letter in (("publishes", "P"), ("subscribes", "S")):
        body = re.search(kind + r'\(\) \{\n  case "\$1" in\n(.*?)\n  esac', text, re.S).group(1)
        for role, names in re.findall(r'^\s*(\w+)\) echo "([^"]*)" ;;', body, re.M):
            for name in re.findall(r'\$(\w+)', names):
                topic = all_topics if name == "all_topics" else {var[name]}
                for t in topic:
                    grants.setdefault((t, role), set()).add(letter)
    return all_topics, grants


def doc_grants(path):
    lines = open(path).read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("| topic | operator |"))
    roles = [c.strip() for c in lines[start].strip("|").split("|")][1:]
    topics, grants = set(), {}
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        topic = cells[0].strip("`")
        topics.add(topic)
        for role, cell in zip(roles, cells[1:]):
            for letter in cell.replace(",", "").split():
                grants.setdefault((topic, role), set()).add(letter)
    return topics, grants


def main():
    root = sys.argv[1]
    code = topics_hpp(root + "/common/dds/topics.hpp")
    script_topics, script = keystore_grants(root + "/deploy/security/make-keystore.sh")
    doc_topics, doc = doc_grants(root + "/docs/security.md")
    problems = []
    for t in sorted(code - script_topics):
        problems.append(f"topic {t} (common/dds/topics.hpp) is missing from make-keystore.sh's all_topics")
    for t in sorted(code - doc_topics):
        problems.append(f"topic {t} (common/dds/topics.hpp) is missing from docs/security.md's table")
    for key in sorted(set(script) | set(doc)):
        if script.get(key, set()) != doc.get(key, set()):
            problems.append(f"{key[0]} for role {key[1]}: make-keystore.sh grants "
                            f"{''.join(sorted(script.get(key, set()))) or 'nothing'}, docs/security.md says "
                            f"{''.join(sorted(doc.get(key, set()))) or 'nothing'}")
    for p in problems:
        print("permission table:", p)
    print(f"permission table: {len(code)} topics, {len(script)} grants checked,",
          "ok" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
