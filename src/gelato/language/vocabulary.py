"""Words about objects: synonyms, colours, fragile things, and simple English plurals.

Grounding uses these to match what people say ("the cup", "the red one", "the glasses") to the exact
names of the scene's objects; the priority rules use the fragility lexicon when an object has no
``fragile`` attribute.
"""

from __future__ import annotations

__all__ = [
    "COLORS",
    "FRAGILE_WORDS",
    "GENERIC_HEADS",
    "HYPERNYMS",
    "KIND_MODIFIERS",
    "NOT_TYPOS",
    "SYNONYM_GROUPS",
    "hypernyms",
    "singular",
    "synonyms",
]

#: groups of interchangeable nouns; a word may sit in several groups.
SYNONYM_GROUPS: tuple[frozenset[str], ...] = tuple(
    frozenset(group.split(","))
    for group in (
        "cup,mug,teacup,coffee cup,beaker",
        "glass,tumbler,wineglass,goblet,beer glass,wine glass",
        "plane,aeroplane,airplane,aircraft,airliner,jet,jetliner",
        "person,human,man,woman,people,operator,worker,someone,guy,individual,user,child,kid",
        "monitor,screen,display,tv,television,tv monitor",
        "laptop,notebook computer,computer",
        "phone,cellphone,smartphone,mobile,cell phone,mobile phone,telephone",
        "sofa,couch,settee",
        "bin,trash can,garbage can,wastebasket,dustbin,rubbish bin,trash",
        "bottle,flask",
        "bowl,dish",
        "plate,dish",
        "table,desk",
        "box,crate,carton,case",
        "lamp,light",
        "plant,potted plant,houseplant,flowerpot,pot plant,fern,cactus,succulent,bonsai,flower,palm",
        "bike,bicycle,cycle",
        "car,automobile,vehicle",
        "dog,puppy,hound,doggy",
        "cat,kitten,kitty",
        "orang,orangutan,orangutang,orang utan",
        "ball,sphere",
        "cube,block",
        "can,tin",
        "jug,pitcher",
        "pan,skillet",
        "rubbish,trash",
        "shelf,rack",
        "cabinet,cupboard",
        "chair,seat",
    )
)

#: kinds of things -> words of their members: "the fruit" can be the apple, "the dog" the retriever.
HYPERNYMS: dict[str, frozenset[str]] = {
    kind: frozenset(members.split(","))
    for kind, members in {
        "fruit": "apple,banana,orange,pear,lemon,lime,grape,peach,plum,strawberry,cherry,mango,pineapple,"
        "melon,watermelon,kiwi,apricot,fig,pomegranate,smith",
        "vegetable": "carrot,potato,tomato,cucumber,pepper,onion,broccoli,cabbage,lettuce,zucchini,eggplant",
        "dog": "retriever,poodle,terrier,husky,labrador,corgi,bulldog,chihuahua,beagle,dachshund,shepherd,"
        "spaniel,collie,pug,boxer,rottweiler,greyhound,dalmatian,malamute,pomeranian,setter,pointer,"
        "bernard,briard,mastiff,newfoundland,doberman,schnauzer,samoyed,akita,whippet,basset,bloodhound,"
        "sheepdog,maltese,weimaraner,vizsla,hound,puppy",
        "cat": "tabby,siamese,persian,kitten",
        "bird": "parrot,heron,eagle,owl,penguin,flamingo,toucan,peacock,ostrich,pigeon,sparrow,crane,"
        "drake,hen",
        "utensil": "spoon,fork,knife,spatula,ladle,whisk,tongs",
        "cutlery": "spoon,fork,knife",
        "tool": "hammer,drill,wrench,screwdriver,saw,pliers,chisel,spanner",
        "furniture": "chair,table,sofa,couch,desk,shelf,bed,cabinet,bench,stool,bookshelf,wardrobe,dresser",
        "vehicle": "car,truck,bike,bicycle,bus,forklift,van,tractor,motorcycle,scooter,cart,kart",
        "drink": "coffee,tea,water,juice,milk,soda,beer,wine",
        "container": "box,crate,jar,bin,can,carton,basket,bucket,tub,bottle",
        "toy": "teddy,doll,ball,block,puzzle,train,kite,yo-yo",
        "animal": "dog,cat,bird,horse,cow,sheep,pig,goat,rabbit,mouse,fish,shark,whale,bear,lion,tiger",
    }.items()
}


#: kinds that a name's modifier says of its object: a "toy airplane" is a toy (a "dog bed" is no dog, a
#: "fruit basket" no fruit: most kind words before a head say what the object is for, not what it is).
KIND_MODIFIERS = frozenset(["toy"])


def hypernyms(words: tuple[str, ...] | list[str]) -> frozenset[str]:
    """The kinds any of these words is a member of ("retriever" -> {"dog", "animal"} via "dog"), or a
    modifier of a name says ("toy airplane" -> {"toy"}, see :data:`KIND_MODIFIERS`)."""
    kinds = {kind for kind, members in HYPERNYMS.items() if any(w in members for w in words)}
    kinds |= {w for w in words[:-1] if w in KIND_MODIFIERS}
    kinds |= {kind for kind, members in HYPERNYMS.items() if kinds & members}
    return frozenset(kinds)


#: colour words: a colour in the phrase must agree with an object's ``color`` attribute or its name.
COLORS = frozenset([
    "red", "green", "blue", "yellow", "orange", "purple", "violet", "pink", "white", "black", "grey", "gray",
    "brown", "silver", "gold", "golden", "beige", "cyan", "magenta", "turquoise", "transparent", "clear",
    "dark", "light",
])  # fmt: skip

#: nouns that stand for "the object" itself: "the red one", "the blue thing".
#: words of instructions that are never typos of an object word ("point" is not "paint", "goal" not
#: "bowl"): the path, its ends, places and speed.
NOT_TYPOS = frozenset([
    "point", "points", "spot", "path", "route", "way", "place", "area", "side", "goal", "end", "start",
    "speed", "pace", "velocity", "stop", "finish", "motion", "height", "level", "line", "shape", "time",
])  # fmt: skip

GENERIC_HEADS = frozenset([
    "one", "ones", "object", "objects", "thing", "things", "item", "items", "machine", "machines", "device",
    "devices", "appliance", "unit", "gadget",
])  # fmt: skip

#: words in a name or category that mark an object as fragile (when it has no ``fragile`` attribute).
FRAGILE_WORDS = frozenset([
    "glass", "glasses", "wineglass", "goblet", "tumbler", "vase", "china", "porcelain", "ceramic", "crystal",
    "egg", "bulb", "lightbulb", "mirror", "screen", "monitor", "display", "laptop", "phone", "cellphone",
    "smartphone", "tablet", "tv", "television", "camera", "lens", "person", "human", "man", "woman",
    "child", "baby", "kid", "people", "hand", "face", "head", "operator", "worker", "cup", "mug", "teacup",
    "plate", "bowl", "bottle", "jar", "window", "lamp", "figurine", "ornament", "sculpture", "glassware",
    "fragile", "delicate", "breakable", "champagne", "flute", "candle", "beaker", "flask", "teapot",
])  # fmt: skip

_INDEX: dict[str, frozenset[str]] = {}
for _group in SYNONYM_GROUPS:
    for _word in _group:
        _INDEX[_word] = _INDEX.get(_word, frozenset()) | _group


def synonyms(word: str) -> frozenset[str]:
    """Every word sharing a synonym group with ``word`` (including itself)."""
    return _INDEX.get(word, frozenset()) | {word}


_IRREGULAR = {
    "people": "person",
    "men": "man",
    "women": "woman",
    "children": "child",
    "feet": "foot",
    "teeth": "tooth",
    "mice": "mouse",
    "knives": "knife",
    "leaves": "leaf",
    "shelves": "shelf",
    "geese": "goose",
    "dice": "die",
    "boxes": "box",
    "glasses": "glass",
    "dishes": "dish",
    "benches": "bench",
    "brushes": "brush",
    "buses": "bus",
    "wolves": "wolf",
    "halves": "half",
}
_NOT_PLURAL_ENDINGS = ("ss", "us", "is", "ous", "ics")


def singular(word: str) -> str:
    """A plain English singular of ``word`` ("vases" -> "vase", "boxes" -> "box", "glass" stays)."""
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if len(word) <= 3 or word.endswith(_NOT_PLURAL_ENDINGS) or not word.endswith("s"):
        return word
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y"
    if word.endswith(("ches", "shes", "xes", "zes", "sses")):
        return word[:-2]
    return word[:-1]
