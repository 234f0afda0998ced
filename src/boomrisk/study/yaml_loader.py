"""The YAML loader of scenario files: repeated keys refused, merge keys with YAML's precedence, YAML 1.2's
floats, integers too long to convert kept as :class:`~boomrisk.study.schema.OversizedInteger`."""

from __future__ import annotations

import re

import yaml

from boomrisk.study.schema import OversizedInteger

__all__ = ["ScenarioLoader"]


_MERGE_TAG = "tag:yaml.org,2002:merge"

#: YAML 1.2's floats that YAML 1.1 (PyYAML) reads as text: an exponent without a decimal point
#: (``2e-2``) or without a sign (``1.5e3``). Only numbers with an exponent: the 1.1 rules already
#: read ``0.02``, ``.5`` and ``5.``, and an integer (``4096``) stays an integer.
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")


class ScenarioLoader(yaml.SafeLoader):
    """YAML's safe loader for scenario files.

    * a key given twice in one mapping is refused (YAML would keep the last silently); merge keys
      (``<<: *defaults``) work, and a key written beside a merge overrides the merged one, as YAML says;
    * YAML 1.2 floats with an exponent (``2e-2``, ``1e-1``, ``1.5e3``) are numbers, not text; this
      also reads back the canonical ``scenario.json``, where JSON writes 0.00001 as ``1e-05``;
    * an integer too long to convert becomes :class:`OversizedInteger`, refused by field.
    """

    def construct_document(self, node):
        """The document, once no mapping in it has a key twice."""
        self._refuse_repeated_keys(node)
        return super().construct_document(node)

    def _refuse_repeated_keys(self, root):
        """Walk every mapping once (aliases and recursive anchors included), before anything is built."""
        stack, visited = [root], set()
        while stack:
            node = stack.pop()
            if id(node) in visited:
                continue
            visited.add(id(node))
            if isinstance(node, yaml.SequenceNode):
                stack.extend(node.value)
            elif isinstance(node, yaml.MappingNode):
                seen = set()
                for key_node, value_node in node.value:
                    stack.append(value_node)
                    if key_node.tag == _MERGE_TAG:
                        continue  # the merged mapping's keys are checked in it; here they may be overridden
                    if not isinstance(key_node, yaml.ScalarNode):
                        continue  # the constructor refuses an unhashable key itself
                    key = self.construct_object(key_node)
                    if key in seen:
                        raise yaml.constructor.ConstructorError(
                            None, None, f"key {key!r} appears twice in one mapping", key_node.start_mark)
                    seen.add(key)

    def flatten_mapping(self, node):
        """Resolve merge keys with YAML's precedence: a key written in the mapping, then the merged
        mappings in order (each as it resolves itself, its own merges included).

        PyYAML's own flattening keeps the first pair of each key in the merged list, which gives
        a merged mapping's overridden value instead of its override (``{<<: *base}`` where base is
        ``{<<: *defaults, damping: 0.03}`` gets the defaults' damping).
        """
        merged, written = [], []
        flattening = self.__dict__.setdefault("_flattening", set())
        if id(node) in flattening:
            raise yaml.constructor.ConstructorError(None, None, "a mapping merges itself (<<: through its own "
                                                    "anchor)", node.start_mark)
        flattening.add(id(node))
        for key_node, value_node in node.value:
            if key_node.tag != _MERGE_TAG:
                if key_node.tag == "tag:yaml.org,2002:value":
                    key_node.tag = "tag:yaml.org,2002:str"
                written.append((key_node, value_node))
                continue
            sources = value_node.value if isinstance(value_node, yaml.SequenceNode) else [value_node]
            for source in sources:
                if not isinstance(source, yaml.MappingNode):
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"expected a mapping or list of mappings for merging, but found {source.id}",
                        source.start_mark)
                self.flatten_mapping(source)
                merged.append(source.value)
        # Built in order, a later pair overriding an earlier one: the last merged mapping first.
        pairs = [pair for source in reversed(merged) for pair in source] + written
        last = {}
        for index, (key_node, _) in enumerate(pairs):
            if isinstance(key_node, yaml.ScalarNode):
                last[self.construct_object(key_node)] = index
        node.value = [pair for index, pair in enumerate(pairs)
                      if not isinstance(pair[0], yaml.ScalarNode) or last[self.construct_object(pair[0])] == index]
        flattening.discard(id(node))

    def construct_yaml_int(self, node):
        """An integer as YAML 1.2 reads it: base-60 and leading-zero octal refused, one too long to convert kept as
        :class:`~boomrisk.study.schema.OversizedInteger`."""
        text = self.construct_scalar(node).replace("_", "").lstrip("+-")
        if ":" in text or (len(text) > 1 and text[0] == "0" and text[1] not in "xXbB"):
            meaning, advice = (("base 60", "write the number in decimal digits, or quote it if it is text")
                               if ":" in text else ("octal", "write the number without a leading 0"))
            raise yaml.constructor.ConstructorError(
                None, None, f"{self.construct_scalar(node)} is an integer in {meaning} to YAML 1.1 "
                f"({super().construct_yaml_int(node)}) but not to YAML 1.2; {advice}", node.start_mark)
        try:
            return super().construct_yaml_int(node)
        except ValueError:  # longer than Python's integer-string limit
            return OversizedInteger(len(text))


ScenarioLoader.add_constructor("tag:yaml.org,2002:int", ScenarioLoader.construct_yaml_int)
ScenarioLoader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))
